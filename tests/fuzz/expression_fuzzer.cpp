// libFuzzer target for the expression parser and the model builder: the input bytes (after a
// selector byte) are one expression, put into a valid spec (the vertical coin) at one of four
// places, each a different path through build_model: a term of the kinetic energy (M by
// differentiation), a Pfaffian constraint row (split into As and Ar), the control potential ϕs,
// or a generalized force. The expression goes through YAML as a double-quoted scalar, escaped, so
// the whole input reaches the parser whatever bytes it holds.
// The selector is the first byte modulo 4, so seeds are text: '0' kinetic energy, '1' row, '2' ϕs, '3' τ.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "fuzz_contract.hpp"

namespace {

std::string quoted(const std::string& bytes) {
  std::string out = "\"";
  for (const char c : bytes) {
    const auto b = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (b < 0x20 || b == 0x7f) {
      static const char* hex = "0123456789ABCDEF";
      out += "\\x";
      out += hex[b >> 4];
      out += hex[b & 0xf];
    } else {
      out += c;  // bytes >= 0x80 stay raw: invalid UTF-8 must be rejected by the reader
    }
  }
  return out + "\"";
}

std::string coin(const std::string& kinetic, const std::string& row, const std::string& potential,
                 const std::string& tau) {
  return "system: vertical_coin\n"
         "parameters:\n"
         "  m: {value: 2.0}\n"
         "  J: {value: 1.5}\n"
         "  Ih: {value: 0.2}\n"
         "  rho: {value: 1.0}\n"
         "coordinates:\n"
         "  s: [x, y, phi]\n"
         "  r: [theta]\n"
         "kinetic_energy: " +
         kinetic +
         "\n"
         "constraints:\n"
         "  - " +
         row +
         "\n"
         "  - dy - rho*sin(theta)*dphi\n"
         "actuation:\n"
         "  inputs: [u_roll, u_steer]\n"
         "  tau: {phi: " +
         tau +
         ", theta: u_steer}\n"
         "control:\n"
         "  target: {x: 0, y: 0, phi: 0, theta: pi/3}\n"
         "  potential: " +
         potential +
         "\n"
         "  gains: {ks: 10, bs: 10, kp: 5, kd: 2.4, w: 2}\n"
         "  pbvc:\n"
         "    profile: {theta: w*t}\n";
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string raw(reinterpret_cast<const char*>(data) + 1, size - 1);
  const std::string ke = "m/2*(dx^2 + dy^2) + J/2*dphi^2 + Ih/2*dtheta^2";
  const std::string row = "dx - rho*cos(theta)*dphi", potential = "ks/2*(x^2 + y^2 + phi^2)", tau = "u_roll";
  std::string text;
  switch (data[0] % 4) {
    case 0:
      text = coin(quoted(ke + " + " + raw), row, potential, tau);
      break;
    case 1:
      text = coin(ke, quoted(raw), potential, tau);
      break;
    case 2:
      text = coin(ke, row, quoted(raw), tau);
      break;
    default:
      text = coin(ke, row, potential, quoted(raw));
      break;
  }
  // To turn a finding into a spec for findings/: PCDGEN_FUZZ_PRINT=1 pcdgen_expression_replay FILE
  if (std::getenv("PCDGEN_FUZZ_PRINT")) std::fwrite(text.data(), 1, text.size(), stdout);
  pcdgen::fuzz::read_and_build(text);
  return 0;
}
