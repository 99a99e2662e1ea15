#pragma once
// Reads a whole input file (YAML, CSV, URDF) as text, or throws InputError naming it:
// missing or unreadable, a directory, or not a regular file (a FIFO would block, a
// device like /dev/zero never ends), or larger than 1 GiB. One place, so every loader says it the same way.

#include <filesystem>
#include <string>

namespace hrcscan {

/// \param[in] what  what the file should be ("YAML file", "URDF file"), for the message
std::string read_input_file(const std::filesystem::path& path, const char* what = "file");

}  // namespace hrcscan
