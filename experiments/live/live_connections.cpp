#include "experiments/live/live_connections.hpp"

#include <sys/epoll.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <system_error>

namespace hrcscan::live {

bool has_request_head(std::string_view bytes) {
  return bytes.find("\r\n\r\n") != std::string_view::npos || bytes.find("\n\n") != std::string_view::npos;
}

ConnectionPool::ConnectionPool(ConnectionLimits limits, Serve serve) : limits_(limits), serve_(std::move(serve)) {
  epoll_fd_ = ::epoll_create1(EPOLL_CLOEXEC);
  if (epoll_fd_ < 0) throw std::system_error(errno, std::generic_category(), "live view: epoll_create1");
  wake_fd_ = ::eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK);
  if (wake_fd_ < 0) {
    const int e = errno;
    ::close(epoll_fd_);
    throw std::system_error(e, std::generic_category(), "live view: eventfd");
  }
  epoll_event ev{};
  ev.events = EPOLLIN;
  ev.data.fd = wake_fd_;
  ::epoll_ctl(epoll_fd_, EPOLL_CTL_ADD, wake_fd_, &ev);
  poller_ = std::thread([this] { poll_loop(); });
  for (int i = 0; i < limits_.workers; ++i) workers_.emplace_back([this] { work_loop(); });
}

ConnectionPool::~ConnectionPool() { shutdown(); }

void ConnectionPool::close_socket(int fd) {
  ::shutdown(fd, SHUT_RDWR);
  ::close(fd);
  open_.fetch_sub(1);
}

void ConnectionPool::close_locked(int fd) {
  ::epoll_ctl(epoll_fd_, EPOLL_CTL_DEL, fd, nullptr);
  waiting_.erase(fd);
  close_socket(fd);
}

void ConnectionPool::add(int fd) {
  std::lock_guard<std::mutex> lock(mutex_);
  open_.fetch_add(1);
  if (stopping_) {
    close_socket(fd);
    return;
  }
  if (open_.load() > limits_.max_connections) {
    // Room for the newest: close the connection that has waited longest for its request.
    auto oldest = waiting_.end();
    for (auto it = waiting_.begin(); it != waiting_.end(); ++it)
      if (oldest == waiting_.end() || it->second.since < oldest->second.since) oldest = it;
    evicted_.fetch_add(1);
    if (oldest == waiting_.end()) {  // every open one is being served: this one waits for nothing
      close_socket(fd);
      return;
    }
    close_locked(oldest->first);
  }
  wait_locked(fd, std::string());
}

void ConnectionPool::wait_locked(int fd, std::string bytes) {
  if (has_request_head(bytes)) {
    ready_.push_back(Ready{fd, std::move(bytes)});
    ready_cv_.notify_one();
    return;
  }
  const auto now = Clock::now();
  Waiting& w = waiting_[fd];
  w.bytes = std::move(bytes);
  w.since = now;
  w.deadline = now + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(limits_.idle_timeout_s));
  epoll_event ev{};
  ev.events = EPOLLIN | EPOLLRDHUP | EPOLLONESHOT;
  ev.data.fd = fd;
  if (::epoll_ctl(epoll_fd_, EPOLL_CTL_ADD, fd, &ev) != 0) close_locked(fd);
}

bool ConnectionPool::read_waiting(int fd, Waiting& w) {
  char buf[4096];
  bool eof = false;
  for (;;) {
    const ssize_t n = ::recv(fd, buf, sizeof buf, MSG_DONTWAIT);
    if (n > 0) {
      w.bytes.append(buf, static_cast<std::size_t>(n));
      if (w.bytes.size() > limits_.max_head_bytes) break;
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    eof = n == 0 || (errno != EAGAIN && errno != EWOULDBLOCK);
    break;
  }
  if (w.bytes.size() > limits_.max_head_bytes && !has_request_head(w.bytes)) {
    close_locked(fd);
    return false;
  }
  if (has_request_head(w.bytes)) {  // a worker's now (a half-closed client still gets its answer)
    ::epoll_ctl(epoll_fd_, EPOLL_CTL_DEL, fd, nullptr);
    ready_.push_back(Ready{fd, std::move(w.bytes)});
    waiting_.erase(fd);
    ready_cv_.notify_one();
    return true;
  }
  if (eof) {
    close_locked(fd);
    return false;
  }
  epoll_event ev{};
  ev.events = EPOLLIN | EPOLLRDHUP | EPOLLONESHOT;
  ev.data.fd = fd;
  if (::epoll_ctl(epoll_fd_, EPOLL_CTL_MOD, fd, &ev) != 0) {
    close_locked(fd);
    return false;
  }
  return true;
}

void ConnectionPool::poll_loop() {
  epoll_event events[64];
  for (;;) {
    const int n = ::epoll_wait(epoll_fd_, events, 64, 100);
    std::lock_guard<std::mutex> lock(mutex_);
    if (stopping_) return;
    for (int i = 0; i < n; ++i) {
      const int fd = events[i].data.fd;
      if (fd == wake_fd_) continue;
      const auto it = waiting_.find(fd);
      if (it != waiting_.end()) read_waiting(fd, it->second);  // else: closed or handed on meanwhile
    }
    const auto now = Clock::now();
    for (auto it = waiting_.begin(); it != waiting_.end();) {
      if (it->second.deadline > now) {
        ++it;
        continue;
      }
      const int fd = it->first;
      ++it;  // close_locked erases fd's entry only
      timed_out_.fetch_add(1);
      close_locked(fd);
    }
  }
}

void ConnectionPool::work_loop() {
  for (;;) {
    Ready job;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      ready_cv_.wait(lock, [this] { return stopping_ || !ready_.empty(); });
      if (stopping_) return;
      job = std::move(ready_.front());
      ready_.pop_front();
    }
    const bool keep = serve_(job.fd, job.bytes);
    std::lock_guard<std::mutex> lock(mutex_);
    if (keep && !stopping_)
      wait_locked(job.fd, std::move(job.bytes));
    else
      close_socket(job.fd);
  }
}

void ConnectionPool::shutdown() {
  std::call_once(shutdown_once_, [this] {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
    }
    const std::uint64_t one = 1;
    [[maybe_unused]] const ssize_t w = ::write(wake_fd_, &one, sizeof one);
    ready_cv_.notify_all();
    if (poller_.joinable()) poller_.join();
    for (auto& t : workers_)
      if (t.joinable()) t.join();
    std::lock_guard<std::mutex> lock(mutex_);
    while (!waiting_.empty()) close_locked(waiting_.begin()->first);
    for (const auto& r : ready_) close_socket(r.fd);
    ready_.clear();
    ::close(wake_fd_);
    ::close(epoll_fd_);
  });
}

}  // namespace hrcscan::live
