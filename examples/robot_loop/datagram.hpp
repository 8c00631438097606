#pragma once
// The two datagrams between the plant (the robot's driver) and the controller; README.md
// "Datagram layout" is the reference. Fixed layouts: a 32-byte header, then IEEE 754 doubles.
// Both processes run on one host, so numbers are in its native byte order; the magic is four
// ASCII bytes so a foreign datagram never decodes by accident.
//
// Every received datagram is hostile until decoded here: its size must be exactly the layout's,
// its header the expected magic, version, dimension and flags, and every number finite and within
// a generous range. Anything else is dropped with the reason counted; nothing is partly used.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>

namespace robot_loop {

inline constexpr std::uint16_t version = 1;
inline constexpr std::size_t header_bytes = 32;
// Larger than any valid datagram of a sensible robot: a bigger one is reported by its real size
// (MSG_TRUNC), never silently cut to fit.
inline constexpr std::size_t max_datagram = 1 << 16;
// No configuration, time or input of a real robot comes near these; a value past them is a
// corrupted or forged datagram, not a measurement.
inline constexpr double max_abs_time = 1e9;   // [s]
inline constexpr double max_abs_value = 1e6;  // q, q̇ and u in the spec's units

// State flags: bit 0, q̇ follows q; bit 1, the plant's last sample (the controller answers it, then
// finishes). Any other bit set is refused: a later version's datagram is not guessed at.
inline constexpr std::uint32_t flag_velocity = 1u << 0, flag_last = 1u << 1;
inline constexpr std::uint32_t known_state_flags = flag_velocity | flag_last;
// The command's status field carries pcdgen's ControlStatus bits (eleven of them).
inline constexpr std::uint32_t known_status_bits = (1u << 11) - 1;

enum class Drop { none, size, header, values, sender, stale };
inline constexpr int drop_kinds = 6;
inline const char* drop_name(Drop d) {
  static constexpr const char* names[] = {"none", "size", "header", "values", "sender", "stale"};
  return names[static_cast<int>(d)];
}

template <int N>
struct StateMessage {
  std::uint64_t seq = 0;
  double t = 0;
  bool has_velocity = false, last = false;
  std::array<double, N> q{}, qdot{};
};

template <int NI>
struct CommandMessage {
  std::uint64_t seq = 0;  // the state's sequence number this command answers
  double t = 0;           // the state's time, echoed
  std::uint32_t status = 0;
  std::array<double, NI> u{};
};

template <int N>
constexpr std::size_t state_bytes(bool has_velocity) {
  return header_bytes + 8 * std::size_t(N) * (has_velocity ? 2 : 1);
}
template <int NI>
constexpr std::size_t command_bytes() {
  return header_bytes + 8 * std::size_t(NI);
}

namespace detail {
template <class T>
void put(unsigned char* p, std::size_t at, T value) {
  std::memcpy(p + at, &value, sizeof value);
}
template <class T>
T get(const unsigned char* p, std::size_t at) {
  T value;
  std::memcpy(&value, p + at, sizeof value);
  return value;
}
inline bool sane(double x, double bound) { return std::isfinite(x) && std::abs(x) <= bound; }

// magic[4] | version u16 | dimension u16 | word u32 | reserved u32 (zero) | seq u64 | t f64
inline void put_header(unsigned char* p, const char (&magic)[5], std::uint16_t dim, std::uint32_t word,
                       std::uint64_t seq, double t) {
  std::memcpy(p, magic, 4);
  put<std::uint16_t>(p, 4, version);
  put<std::uint16_t>(p, 6, dim);
  put<std::uint32_t>(p, 8, word);
  put<std::uint32_t>(p, 12, 0);
  put<std::uint64_t>(p, 16, seq);
  put<double>(p, 24, t);
}
inline bool header_matches(const unsigned char* p, const char (&magic)[5], std::uint16_t dim) {
  return std::memcmp(p, magic, 4) == 0 && get<std::uint16_t>(p, 4) == version && get<std::uint16_t>(p, 6) == dim &&
         get<std::uint32_t>(p, 12) == 0;
}
}  // namespace detail

// Encoders write into `out` (at least the layout's size) and return the byte count.
template <int N>
std::size_t encode_state(const StateMessage<N>& m, unsigned char* out) {
  const std::uint32_t flags = (m.has_velocity ? flag_velocity : 0u) | (m.last ? flag_last : 0u);
  detail::put_header(out, "PCDS", N, flags, m.seq, m.t);
  for (int i = 0; i < N; ++i) detail::put<double>(out, header_bytes + 8 * i, m.q[i]);
  if (m.has_velocity)
    for (int i = 0; i < N; ++i) detail::put<double>(out, header_bytes + 8 * (N + i), m.qdot[i]);
  return state_bytes<N>(m.has_velocity);
}

template <int NI>
std::size_t encode_command(const CommandMessage<NI>& m, unsigned char* out) {
  detail::put_header(out, "PCDC", NI, m.status, m.seq, m.t);
  for (int i = 0; i < NI; ++i) detail::put<double>(out, header_bytes + 8 * i, m.u[i]);
  return command_bytes<NI>();
}

// `size` is the datagram's real size (it may exceed the buffer: then it is refused unread).
template <int N>
Drop decode_state(const unsigned char* p, std::size_t size, StateMessage<N>& m) {
  if (size != state_bytes<N>(false) && size != state_bytes<N>(true)) return Drop::size;
  if (!detail::header_matches(p, "PCDS", N)) return Drop::header;
  const std::uint32_t flags = detail::get<std::uint32_t>(p, 8);
  if (flags & ~known_state_flags) return Drop::header;
  const bool has_velocity = (flags & flag_velocity) != 0;
  if (size != state_bytes<N>(has_velocity)) return Drop::size;  // the flag and the size disagree
  StateMessage<N> d;
  d.seq = detail::get<std::uint64_t>(p, 16);
  d.t = detail::get<double>(p, 24);
  d.has_velocity = has_velocity;
  d.last = (flags & flag_last) != 0;
  bool ok = detail::sane(d.t, max_abs_time);
  for (int i = 0; i < N; ++i) ok &= detail::sane(d.q[i] = detail::get<double>(p, header_bytes + 8 * i), max_abs_value);
  for (int i = 0; has_velocity && i < N; ++i)
    ok &= detail::sane(d.qdot[i] = detail::get<double>(p, header_bytes + 8 * (N + i)), max_abs_value);
  if (!ok) return Drop::values;
  m = d;  // only a datagram that passed every check reaches the caller
  return Drop::none;
}

template <int NI>
Drop decode_command(const unsigned char* p, std::size_t size, CommandMessage<NI>& m) {
  if (size != command_bytes<NI>()) return Drop::size;
  if (!detail::header_matches(p, "PCDC", NI)) return Drop::header;
  CommandMessage<NI> d;
  d.status = detail::get<std::uint32_t>(p, 8);
  if (d.status & ~known_status_bits) return Drop::header;
  d.seq = detail::get<std::uint64_t>(p, 16);
  d.t = detail::get<double>(p, 24);
  bool ok = detail::sane(d.t, max_abs_time);
  for (int i = 0; i < NI; ++i) ok &= detail::sane(d.u[i] = detail::get<double>(p, header_bytes + 8 * i), max_abs_value);
  if (!ok) return Drop::values;
  m = d;
  return Drop::none;
}

}  // namespace robot_loop
