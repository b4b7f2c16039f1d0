// The Arm semihosting calls the target harness uses (files on the host, the
// exit code), through QEMU's `-semihosting`. No stdio: what is written is
// what the harness formats itself.
#pragma once

#include <cstddef>
#include <cstdint>

namespace hst::embedded {

// A host file, or -1 when it cannot be opened. `mode` is "rb" or "wb".
int open_file(const char* path, const char* mode);
// Bytes read into `data` (size bytes wanted); fewer at the end of the file.
std::size_t read_file(int handle, void* data, std::size_t size);
bool write_file(int handle, const void* data, std::size_t size);
long file_length(int handle);
void close_file(int handle);
// A line on the host's standard output.
void print(const char* text);
[[noreturn]] void exit_with(int code);

}  // namespace hst::embedded
