# hrcscan deploy — loopback defaults: the robot controller, the Net F/T and
# the haptic bridge all on this machine (127.0.0.1), e.g. the protocol
# emulators of tests/emulator. For the real setup copy this file and set the
# addresses: the robot's, the sensor's, and this PC's NIC facing them.
# hrcscan binds and connects only to these numeric addresses.
# Relative paths are relative to this file; `log` to the working directory.

period_s: 0.02                      # control period = the TT sample time t (whole ms)
duration_s: 0                       # 0: until Ctrl-C or a stop
log: deploy_log.csv                 # the tick log (DESIGN.md; `hrcscan replay` reads it)
controller: ../config/controller.yaml   # a controller YAML; or a mapping of its keys laid over
                                    #   `file:` (default ../config/controller.yaml), e.g.
                                    #   {file: ../config/controller.yaml, ft_filter: {cutoff_hz: 0.5}}
params: []                          # parameters YAML files (load, friction, gains), merged in order;
                                    # `--params` on the command line merges more. deploy refuses to
                                    # run without a load (`hrcscan calibrate`) and a friction mu_k
                                    # (`hrcscan identify-friction`) from these files, and without gains
                                    # whose gains.validated.latency_s covers the command latency below;
                                    # --no-load-compensation, --no-friction-compensation and
                                    # --allow-unvalidated-gains are explicit choices (logged). For the
                                    # emulators: --params ../params/emulator.yaml (their truth).
# timing_file: timing.yaml          # the robot's measured timing (`hrcscan identify-latency`), or a
# timing: {lookahead_s: 0.1}        #   `timing:` section (not both); its lookahead_s (+ half jitter_s)
                                    #   is the command latency the gains must be validated for.
                                    #   Absent: robot.lookahead_s.

robot:                              # Elite EC63 / EC66 / EC612
  address: 127.0.0.1                # controller IPv4
  command_port: 8055                # JSON-RPC
  monitor_port: 8056                # 8 ms state frames
  connect_timeout_s: 2.0
  reply_timeout_s: 0.5              # every start-up command reply; the TT state poll while streaming
  stream_reply_timeout_s: 0.1       # each TT target's reply while streaming (tt_response): none in time stops
  hold_reply_timeout_s: 0.1         # protective stop: the replies to the buffer clear and to `stop`
                                    #   (both are always sent, independently)
  tt_response: true                 # TT response_enable 1: every target answered, a rejected one
                                    #   stops at the next tick; false (0): the controller never answers
                                    #   and only max_tracking_error_deg sees a rejected target
  servo_timeout_s: 5.0              # set_servo_status until getServoStatus reports on
  lookahead_s: 0.1                  # TT lookahead (whole ms, 0.01-1.0)
  smoothness: 0.1                   # TT smoothness gain (0-1)
  monitor_stale_s: 0.04             # no new monitor frame for this long: stop (frames come every 8 ms)
  state_poll_period_s: 0.2          # get_transparent_transmission_state while streaming
  urdf: ../robots/elite_ec66.urdf
  base_link: ""                     # "": the URDF root
  tip_link: tcp                     # the IK target link (our URDF ends at the probe tip)
  tool_offset_m: [0, 0, 0]          # TCP in tip_link, if tip_link is not the TCP
  tool_quat_wxyz: [1, 0, 0, 0]
  pose_source: fk                   # fk: our FK of the measured joints | controller: its machinePose
  tcp_check_m: 0.002                # start-up: the controller's TCP vs our FK (0: no check);
  tcp_check_deg: 1.0                #   set the controller's tool to match tip_link + tool offset
  max_joint_speed_fraction: 1.0     # an IK step faster than this fraction of the URDF limits stops
  max_tracking_error_deg: 1.0       # per joint (one number, or six), (0, 45]: |commanded - measured| while
                                    #   streaming, "commanded" being what the TT lookahead model says the arm
                                    #   plays at the monitor frame's time (+-one period + one frame)
  command_channel: tt               # tt: transparent transmission of joint targets (the keys above) |
                                    #   speed: one moveBySpeedl (TCP twist in the base frame) per tick, no
                                    #   buffer; the arm decelerates to rest by itself speed_t_s after the
                                    #   last command (a killed process, a lost link); hold: stopl + stop.
                                    #   Not yet measured on a real EC: tt stays the default (issue 22)
  speed_t_s: 0.06                   # speed: each command's t (s), >= the control period (a few periods)
  speed_acc_m_s2: 1.0               # speed: acc of each moveBySpeedl and of stopl (m/s^2; mm/s^2 on the wire)
  speed_arot_rad_s2: 5.0            # speed: arot, the rotational acceleration (rad/s^2)
  speed_rotation_unit: rad          # speed: rad | deg: the rotation on the wire (Elite's manual: rad/s;
                                    #   Elite's Python SDK docstring: deg/s); check on your firmware
  speed_max_m_s: 0.25               # speed: a twist faster than this stops (m/s) ...
  speed_max_rad_s: 1.0              #   ... or turning faster than this (rad/s)
  speed_delay_s: 0.02               # speed: the tracking model's command delay (identify-latency
                                    #   --channel speed measures it: its timing block's speed_delay_s)
  max_tracking_error_m: 0.002       # speed: |measured TCP - the speed-channel model| (m), plus one period
                                    #   and frame at the commanded speed; the orientation gets
                                    #   max_tracking_error_deg's largest entry
  speed_track_window_s: 0.25        # speed: the model starts again from the measured pose this often (s)
# Also stops while streaming, not configurable: any monitor frame not showing running (3), servo
# on, remote mode, motors synchronised, no e-stop, no collision; a monitor timestamp that does
# not advance for monitor_stale_s. At start, a latched alarm or collision refuses to start
# (`hrcscan deploy --clear-alarm` is the operator's explicit decision to clear it; logged).

ft:                                 # ATI Net F/T (RDT over UDP)
  address: 127.0.0.1                # sensor IPv4
  port: 49152
  local_address: 127.0.0.1          # this PC's address facing the sensor
  counts_per_force: 1000000         # from the sensor's web page (counts per N)
  counts_per_torque: 1000000        # counts per N·m
  stale_s: 0.01                     # no record for this long: stop (records come every 1 ms;
                                    #   below ~10 ms an unprivileged process sees false alarms)
  bias_on_start: false              # software bias (zero) at start; leave false when
                                    # `hrcscan calibrate` estimated the bias
  start_timeout_s: 1.0
  config_port: 80                   # the sensor's configuration page (HTTP, netftapi2.xml): its cfgcpf /
                                    #   cfgcpt must equal counts_per_force / _torque; 0: not read.
                                    #   No answer: a note, not checked; a malformed page stops
  config_timeout_s: 0.5
  free_space_limit_n: 1.0           # deploy start-up, probe in free space: |raw - (bias + load gravity)|
                                    #   must be below this (N), else a wrong scale or load stops
# Also stops, not configurable: ft_sequence not advancing for stale_s, a sequence restart (the
# sensor rebooted), any nonzero status word.

haptic:                             # the haptic UDP packet (core/drivers/HAPTIC_PACKET.md)
  bind_address: 127.0.0.1           # listen here. Not a loopback address (a master on another PC):
                                    #   key_file is required
  port: 49200
  # key_file: haptic.key            # `hrcscan keygen --out haptic.key` (mode 0600; relative to this
                                    #   file): only signed version 2 packets are then accepted. This
                                    #   loopback example has none, so it takes unsigned version 1 (the
                                    #   emulator demo); version 1 is refused on any other bind_address
  sender_address: ""                # "": accept from any sender; else only this IPv4 (a filter, not
                                    #   authentication: source addresses are easily spoofed; 0.0.0.0
                                    #   is refused)
  stale_s: 0.05                     # no packet for this long: stop
  start_timeout_s: 10               # wait this long for the first packet

realtime:                           # the control loop (core/robot/session.hpp); `--realtime` sets enabled
  enabled: false                    # true (or --realtime): SCHED_FIFO, CPU affinity, locked memory
  priority: 80                      # SCHED_FIFO priority of the control thread (1-98); the watchdog
                                    #   runs one above it, the log writer and driver threads stay normal
  cpu: -1                           # pin the control thread to this CPU; -1: not pinned
  lock_memory: true                 # mlockall(MCL_CURRENT | MCL_FUTURE)
  best_effort: false                # false: a request the OS refuses is one error line and exit 2
                                    #   (before any device is touched); true: a warning, run without it
  max_consecutive_overruns: 5       # ticks in a row ending past their next deadline stop (1-1000)
                                    #   as tick_overrun; a missed deadline is always skipped, never made up
  watchdog_periods: 3               # no tick started for this many periods (2-100): a watchdog thread
                                    #   holds the robot (buffer clear + stop) and the run stops as watchdog
  log_ring_ticks: 4096              # tick records between the control thread and the log writer thread
                                    #   (16-1048576; 4096 = 82 s at 50 Hz); full: the run stops as log_failure
