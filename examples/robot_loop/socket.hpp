#pragma once
// UNIX-domain datagram sockets in a private directory: the plant binds DIR/plant.sock, the
// controller DIR/controller.sock, and each sends to the other's path. Chosen over UDP so that no
// port is shared with anything else on the host (parallel test runs cannot collide) and so that
// the file system's permissions decide who may talk: the directory must be the user's own with no
// access for group or others, and a datagram from any path but the peer's is dropped.
#include <fcntl.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

#include "datagram.hpp"

namespace robot_loop {

// Why `dir` may not hold the sockets, or "" when it may.
inline std::string private_dir_problem(const std::string& dir) {
  struct stat st;
  if (::lstat(dir.c_str(), &st) != 0) return dir + ": " + std::strerror(errno);
  if (!S_ISDIR(st.st_mode)) return dir + ": not a directory (a symbolic link is not accepted)";
  if (st.st_uid != ::geteuid()) return dir + ": owned by another user";
  if (st.st_mode & 077) return dir + ": group or others have access (chmod 700, or make it with mktemp -d)";
  return "";
}

enum class Received { datagram, timeout, interrupted, error };

class DatagramSocket {
 public:
  DatagramSocket() = default;
  DatagramSocket(const DatagramSocket&) = delete;
  DatagramSocket& operator=(const DatagramSocket&) = delete;
  ~DatagramSocket() {
    if (fd_ >= 0) ::close(fd_);
    if (bound_) ::unlink(own_.sun_path);
  }

  // Binds DIR/own and addresses DIR/peer; on failure returns false with `error` set.
  bool open(const std::string& dir, const char* own, const char* peer, std::string& error) {
    if (error = private_dir_problem(dir); !error.empty()) return false;
    if (!address(dir + "/" + own, own_, error) || !address(dir + "/" + peer, peer_, error)) return false;
    fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    if (fd_ < 0) return error = std::string("socket: ") + std::strerror(errno), false;
    // A socket file left by a killed run of ours is replaced; anything else at the path is not.
    struct stat st;
    if (::lstat(own_.sun_path, &st) == 0) {
      if (!S_ISSOCK(st.st_mode)) return error = std::string(own_.sun_path) + ": exists and is not a socket", false;
      ::unlink(own_.sun_path);
    }
    if (::bind(fd_, reinterpret_cast<const sockaddr*>(&own_), sizeof own_) != 0)
      return error = std::string(own_.sun_path) + ": bind: " + std::strerror(errno), false;
    bound_ = true;
    return true;
  }

  // False when the peer is not there (yet): not bound, or its queue full. The caller retries.
  bool send(const unsigned char* data, std::size_t size) {
    const ssize_t sent =
        ::sendto(fd_, data, size, MSG_DONTWAIT, reinterpret_cast<const sockaddr*>(&peer_), sizeof peer_);
    return sent == static_cast<ssize_t>(size);
  }

  // Waits up to timeout_ms (−1: for ever) for one datagram from the peer's path into `buffer`;
  // `size` is its real size, larger than the buffer when it did not fit. Datagrams from other
  // senders are counted in `foreign` and skipped.
  Received receive(unsigned char* buffer, std::size_t capacity, int timeout_ms, std::size_t& size, long& foreign) {
    for (;;) {
      pollfd p{fd_, POLLIN, 0};
      const int ready = ::poll(&p, 1, timeout_ms);
      if (ready < 0) return errno == EINTR ? Received::interrupted : Received::error;
      if (ready == 0) return Received::timeout;
      sockaddr_un from{};
      socklen_t from_size = sizeof from;
      // MSG_TRUNC: the return value is the datagram's full size even when it was cut to fit.
      const ssize_t n = ::recvfrom(fd_, buffer, capacity, MSG_TRUNC | MSG_DONTWAIT,
                                   reinterpret_cast<sockaddr*>(&from), &from_size);
      if (n < 0) {
        if (errno == EAGAIN || errno == EWOULDBLOCK) continue;
        return errno == EINTR ? Received::interrupted : Received::error;
      }
      if (!from_peer(from, from_size)) {
        ++foreign;
        continue;  // the wait starts again: a flood of foreign datagrams only delays a timeout
      }
      size = static_cast<std::size_t>(n);
      return Received::datagram;
    }
  }

 private:
  static bool address(const std::string& path, sockaddr_un& a, std::string& error) {
    a = {};
    a.sun_family = AF_UNIX;
    if (path.size() >= sizeof a.sun_path)
      return error = path + ": longer than a UNIX socket path may be (" + std::to_string(sizeof a.sun_path - 1) +
                     " bytes)",
             false;
    std::memcpy(a.sun_path, path.c_str(), path.size() + 1);
    return true;
  }

  bool from_peer(const sockaddr_un& from, socklen_t from_size) const {
    // An unbound sender has no path (from_size covers the family only) and is never the peer.
    if (from_size <= offsetof(sockaddr_un, sun_path) || from.sun_family != AF_UNIX) return false;
    const std::size_t length = from_size - offsetof(sockaddr_un, sun_path);
    const std::size_t peer_length = std::strlen(peer_.sun_path);
    return length >= peer_length && std::memcmp(from.sun_path, peer_.sun_path, peer_length) == 0 &&
           (length == peer_length || from.sun_path[peer_length] == '\0');
  }

  int fd_ = -1;
  bool bound_ = false;
  sockaddr_un own_{}, peer_{};
};

}  // namespace robot_loop
