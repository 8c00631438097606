// The decoders of datagram.hpp against malformed input: each kind of damage is refused with its
// reason and leaves the caller's message untouched; good datagrams round-trip bit for bit.
// Exit code 0 when every check holds; each failure is printed.
#include <cstdio>
#include <limits>

#include "datagram.hpp"

namespace {

using namespace robot_loop;
constexpr int N = 9, NI = 6;  // the 3-robot experiment's sizes; the layout does not depend on them
int failures = 0;

void check(bool ok, const char* what) {
  if (!ok) {
    std::printf("FAILED: %s\n", what);
    ++failures;
  }
}

StateMessage<N> sample_state(bool velocity) {
  StateMessage<N> m;
  m.seq = 123456789012345ull;
  m.t = 12.5;
  m.has_velocity = velocity;
  for (int i = 0; i < N; ++i) m.q[i] = 0.1 * i - 0.3, m.qdot[i] = -0.01 * i;
  return m;
}

// Decoding `bytes` of `b` fails for `why`, and the target keeps its sentinel sequence number.
void refused(const unsigned char* b, std::size_t bytes, Drop why, const char* what) {
  StateMessage<N> out;
  out.seq = 42;
  const Drop d = decode_state<N>(b, bytes, out);
  if (d != why) std::printf("  %s: got %s, expected %s\n", what, drop_name(d), drop_name(why));
  check(d == why && out.seq == 42, what);
}

}  // namespace

int main() {
  unsigned char b[state_bytes<N>(true) + 64] = {};
  for (const bool velocity : {false, true}) {
    const StateMessage<N> m = sample_state(velocity);
    const std::size_t size = encode_state<N>(m, b);
    check(size == (velocity ? 32u + 144u : 32u + 72u), "state size is 32 + 8 n (+ 8 n with q̇)");
    StateMessage<N> back;
    check(decode_state<N>(b, size, back) == Drop::none, "a good state decodes");
    check(back.seq == m.seq && back.t == m.t && back.has_velocity == velocity && !back.last && back.q == m.q,
          "a good state round-trips");
    check(!velocity || back.qdot == m.qdot, "q̇ round-trips");
    refused(b, size - 1, Drop::size, "truncated by one byte");
    refused(b, size + 8, Drop::size, "one field too many");
    refused(b, 0, Drop::size, "empty");
    refused(b, max_datagram + 1, Drop::size, "larger than the buffer");
    b[1] = 'X';
    refused(b, size, Drop::header, "wrong magic");
    encode_state<N>(m, b);
    detail::put<std::uint16_t>(b, 4, version + 1);
    refused(b, size, Drop::header, "another version");
    encode_state<N>(m, b);
    detail::put<std::uint16_t>(b, 6, N + 1);
    refused(b, size, Drop::header, "another dimension");
    encode_state<N>(m, b);
    detail::put<std::uint32_t>(b, 8, detail::get<std::uint32_t>(b, 8) | 1u << 16);
    refused(b, size, Drop::header, "an unknown flag");
    encode_state<N>(m, b);
    detail::put<std::uint32_t>(b, 12, 1);
    refused(b, size, Drop::header, "reserved word not zero");
    encode_state<N>(m, b);
    detail::put<std::uint32_t>(b, 8, detail::get<std::uint32_t>(b, 8) ^ flag_velocity);  // says the other size
    refused(b, size, Drop::size, "velocity flag and size disagree");
    for (const double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                             -std::numeric_limits<double>::infinity(), 2 * max_abs_value}) {
      StateMessage<N> damaged = m;
      damaged.q[N - 1] = bad;
      refused(b, encode_state<N>(damaged, b), Drop::values, "a bad coordinate");
      damaged = m;
      damaged.t = bad * max_abs_time;  // past the time bound whatever bad is
      refused(b, encode_state<N>(damaged, b), Drop::values, "a bad time");
      if (velocity) {
        damaged = m;
        damaged.qdot[0] = bad;
        refused(b, encode_state<N>(damaged, b), Drop::values, "a bad velocity");
      }
    }
  }
  // The last flag survives; a command answers with seq, t, status and u.
  StateMessage<N> last = sample_state(false);
  last.last = true;
  StateMessage<N> back;
  check(decode_state<N>(b, encode_state<N>(last, b), back) == Drop::none && back.last, "the last flag round-trips");

  CommandMessage<NI> c;
  c.seq = 7;
  c.t = 0.25;
  c.status = 1u << 8;
  for (int i = 0; i < NI; ++i) c.u[i] = 0.5 - 0.2 * i;
  const std::size_t size = encode_command<NI>(c, b);
  check(size == 32u + 48u, "command size is 32 + 8 ni");
  CommandMessage<NI> got;
  check(decode_command<NI>(b, size, got) == Drop::none && got.seq == 7 && got.t == 0.25 && got.status == c.status &&
            got.u == c.u,
        "a good command round-trips");
  const auto command_refused = [&](std::size_t bytes, Drop why, const char* what) {
    CommandMessage<NI> out;
    out.seq = 42;
    check(decode_command<NI>(b, bytes, out) == why && out.seq == 42, what);
  };
  command_refused(size - 8, Drop::size, "a command without its last input");
  command_refused(state_bytes<N>(false), Drop::size, "a state where a command belongs");
  encode_state<N>(last, b);
  command_refused(size, Drop::header, "a state's bytes cut to a command's size");
  encode_command<NI>(c, b);
  b[3] = 'S';
  command_refused(size, Drop::header, "a command with the state's magic");
  CommandMessage<NI> odd = c;
  odd.status = 1u << 11;  // no ControlStatus has bit 11
  command_refused(encode_command<NI>(odd, b), Drop::header, "an unknown status bit");
  CommandMessage<NI> damaged = c;
  damaged.u[NI - 1] = std::numeric_limits<double>::quiet_NaN();
  command_refused(encode_command<NI>(damaged, b), Drop::values, "a NaN input");
  damaged = c;
  damaged.u[0] = -1e300;
  command_refused(encode_command<NI>(damaged, b), Drop::values, "a huge input");
  std::printf("%s\n", failures ? "datagram checks FAILED" : "datagram checks passed");
  return failures ? 1 : 0;
}
