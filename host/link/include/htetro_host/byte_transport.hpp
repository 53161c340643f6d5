// Byte transports under the link client: anything that moves bytes both
// ways. FdTransport wraps a file descriptor (a serial port, a pty);
// SerialPort opens a tty raw 8N1 at a baud rate (termios); BytePipe is an
// in-process pair of ends (tests, the simavr harness's --bench mode).
#pragma once

#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <utility>

namespace htetro::host {

class ByteTransport {
 public:
  virtual ~ByteTransport() = default;
  /// Writes all n bytes (blocking briefly if the device is full). false when
  /// the transport is closed or failed.
  virtual bool write(const uint8_t* data, size_t n) = 0;
  /// Reads up to cap bytes, waiting at most timeout_s [s] for the first one.
  /// Returns the count (0: nothing within the timeout), or -1 when the
  /// transport is closed (device gone, peer hung up).
  virtual long read(uint8_t* out, size_t cap, double timeout_s) = 0;
  /// Closes and opens again (serial ports); false if that is impossible.
  virtual bool reopen(std::string* error) {
    if (error) *error = "this transport cannot reconnect";
    return false;
  }
};

/// A file descriptor (non-blocking internally). Owns fd when own is true.
class FdTransport : public ByteTransport {
 public:
  FdTransport(int fd, bool own) : fd_(fd), own_(own) {}
  ~FdTransport() override;
  FdTransport(const FdTransport&) = delete;
  FdTransport& operator=(const FdTransport&) = delete;
  bool write(const uint8_t* data, size_t n) override;
  long read(uint8_t* out, size_t cap, double timeout_s) override;
  int fd() const { return fd_; }

 protected:
  void close_fd();
  int fd_;
  bool own_;
};

/// A serial device, raw 8N1, no flow control, exclusive (TIOCEXCL + flock).
class SerialPort final : public FdTransport {
 public:
  /// Opens path at baud; nullptr and a one-line *error ("cannot open
  /// /dev/ttyACM0: No such file or directory", "... is busy (used by another
  /// program)", "unsupported baud rate 1234") on failure.
  /// "... is not a serial port" for a path that is not a tty.
  static std::unique_ptr<SerialPort> open(const std::string& path, unsigned baud, std::string* error);
  /// Releases the exclusive mode (TIOCNXCL) before closing, so the next
  /// program (a non-root user's second `track`) can open the device.
  ~SerialPort() override;
  bool reopen(std::string* error) override;
  const std::string& path() const { return path_; }
  /// The baud rates open() accepts (9600 ... 1000000).
  static bool baud_supported(unsigned baud);

 private:
  SerialPort(int fd, std::string path, unsigned baud)
      : FdTransport(fd, true), path_(std::move(path)), baud_(baud) {}
  static int open_fd(const std::string& path, unsigned baud, std::string* error);
  void release();
  std::string path_;
  unsigned baud_;
};

/// One end of an in-process byte pipe (thread-safe). make_byte_pipe() gives
/// two connected ends; closing one makes the other read -1.
class BytePipeEnd final : public ByteTransport {
 public:
  struct Channel {
    std::mutex m;
    std::condition_variable cv;
    std::deque<uint8_t> bytes;
    bool closed = false;
  };
  BytePipeEnd(std::shared_ptr<Channel> in, std::shared_ptr<Channel> out)
      : in_(std::move(in)), out_(std::move(out)) {}
  ~BytePipeEnd() override { close(); }
  bool write(const uint8_t* data, size_t n) override;
  long read(uint8_t* out, size_t cap, double timeout_s) override;
  /// Non-blocking variants for a byte-by-byte simulator loop.
  bool pop(uint8_t* b);
  void close();

 private:
  std::shared_ptr<Channel> in_, out_;
};

std::pair<std::unique_ptr<BytePipeEnd>, std::unique_ptr<BytePipeEnd>> make_byte_pipe();

}  // namespace htetro::host
