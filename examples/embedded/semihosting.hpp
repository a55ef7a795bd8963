// Output and exit status of a bare-metal image through Arm semihosting (bkpt 0xAB): QEMU (or
// a debug probe) prints the text and returns the exit code. No newlib stdio: text is built in
// a fixed buffer by Text, which formats integers and numbers without printf or the heap.
#pragma once

#include <cstddef>
#include <cstdint>

namespace spart::embedded {

inline int semihost(int operation, const void* argument) {
  register int r0 __asm__("r0") = operation;
  register const void* r1 __asm__("r1") = argument;
  __asm__ volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

/// SYS_WRITE0: a zero-terminated string to the debugger's console.
inline void write(const char* text) { semihost(0x04, text); }

/// SYS_EXIT_EXTENDED with ADP_Stopped_ApplicationExit: ends the program with `status`.
[[noreturn]] inline void exit(int status) {
  const std::uint32_t block[2] = {0x20026u, static_cast<std::uint32_t>(status)};
  semihost(0x20, block);
  for (;;) {
  }
}

/// A line of text in a fixed buffer (longer text is cut).
class Text {
 public:
  Text& operator<<(const char* s) {
    while (*s && size_ + 1 < sizeof buffer_) buffer_[size_++] = *s++;
    buffer_[size_] = '\0';
    return *this;
  }
  Text& operator<<(long value) {
    char digits[24];
    int n = 0;
    unsigned long v = value < 0 ? 0ul - static_cast<unsigned long>(value) : static_cast<unsigned long>(value);
    do {
      digits[n++] = static_cast<char>('0' + v % 10);
      v /= 10;
    } while (v);
    if (value < 0) *this << "-";
    char out[24];
    for (int i = 0; i < n; ++i) out[i] = digits[n - 1 - i];
    out[n] = '\0';
    return *this << out;
  }
  Text& operator<<(int value) { return *this << static_cast<long>(value); }
  Text& operator<<(unsigned value) { return *this << static_cast<long>(value); }
  Text& operator<<(unsigned long value) { return *this << static_cast<long>(value); }
  /// Scientific notation with 6 significant digits, for reports (not for exchanging numbers).
  Text& operator<<(double x) {
    if (x != x) return *this << "nan";
    if (x < 0) {
      *this << "-";
      x = -x;
    }
    if (x > 1.7e308) return *this << "inf";
    int exponent = 0;
    if (x != 0) {
      while (x >= 10) { x /= 10; ++exponent; }
      while (x < 1) { x *= 10; --exponent; }
    }
    long mantissa = static_cast<long>(x * 100000 + 0.5);  // 6 digits
    if (mantissa >= 1000000) { mantissa /= 10; ++exponent; }
    char m[8];
    for (int i = 5; i >= 0; --i) { m[i] = static_cast<char>('0' + mantissa % 10); mantissa /= 10; }
    const char head[2] = {m[0], '\0'};
    const char tail[6] = {m[1], m[2], m[3], m[4], m[5], '\0'};
    return *this << head << "." << tail << "e" << (exponent < 0 ? "-" : "+") << static_cast<long>(exponent < 0 ? -exponent : exponent);
  }
  Text& operator<<(float x) { return *this << static_cast<double>(x); }
  const char* c_str() const { return buffer_; }
  void print() {
    *this << "\n";
    write(buffer_);
    size_ = 0;
    buffer_[0] = '\0';
  }

 private:
  char buffer_[256] = {};
  std::size_t size_ = 0;
};

}  // namespace spart::embedded
