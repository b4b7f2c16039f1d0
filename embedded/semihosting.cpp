// Semihosting calls: r0 the operation, r1 its argument block, bkpt 0xAB
// (the M-profile trap); r0 comes back with the result.
#include "embedded/semihosting.hpp"

#include <cstring>

namespace hst::embedded {
namespace {

enum Operation : std::uint32_t {
  kOpen = 0x01,
  kClose = 0x02,
  kWrite0 = 0x04,
  kWrite = 0x05,
  kRead = 0x06,
  kFileLength = 0x0C,
  kExitExtended = 0x20,
};

std::int32_t call(std::uint32_t operation, const void* arguments) {
  register std::uint32_t r0 asm("r0") = operation;
  register const void* r1 asm("r1") = arguments;
  asm volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
  return static_cast<std::int32_t>(r0);
}

}  // namespace

int open_file(const char* path, const char* mode) {
  // The mode number of fopen's string: "rb" 1, "wb" 5.
  const std::uint32_t code = std::strcmp(mode, "wb") == 0 ? 5 : 1;
  const std::uint32_t arguments[3] = {reinterpret_cast<std::uint32_t>(path), code,
                                      static_cast<std::uint32_t>(std::strlen(path))};
  return call(kOpen, arguments);
}

std::size_t read_file(int handle, void* data, std::size_t size) {
  const std::uint32_t arguments[3] = {static_cast<std::uint32_t>(handle),
                                      reinterpret_cast<std::uint32_t>(data), size};
  return size - static_cast<std::size_t>(call(kRead, arguments));  // returns bytes not read
}

bool write_file(int handle, const void* data, std::size_t size) {
  const std::uint32_t arguments[3] = {static_cast<std::uint32_t>(handle),
                                      reinterpret_cast<std::uint32_t>(data), size};
  return call(kWrite, arguments) == 0;  // returns bytes not written
}

long file_length(int handle) {
  const std::uint32_t arguments[1] = {static_cast<std::uint32_t>(handle)};
  return call(kFileLength, arguments);
}

void close_file(int handle) {
  const std::uint32_t arguments[1] = {static_cast<std::uint32_t>(handle)};
  call(kClose, arguments);
}

void print(const char* text) {
  call(kWrite0, text);
  call(kWrite0, "\n");
}

void exit_with(int code) {
  // ADP_Stopped_ApplicationExit with the exit code (SYS_EXIT_EXTENDED).
  const std::uint32_t arguments[2] = {0x20026, static_cast<std::uint32_t>(code)};
  call(kExitExtended, arguments);
  for (;;) {
  }
}

}  // namespace hst::embedded
