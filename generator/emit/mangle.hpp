#pragma once
// The C++ identifier of every spec name in generated code. Each kind of name gets its own prefix,
// so a spec name can never be a macro (NAN, EOF, errno, linux under gnu++20, ...), a keyword, a
// standard-library name (std) or a name the generator emits itself (Model, Params, pbsc_thresholds, the
// arguments q and dq, the temporaries t0, t1, ...):
//   - the prefixes end in '_', and no generated name starts with one of them;
//   - generated locals and temporaries (t0, rhs0) have no '_' after their first letter;
//   - no macro of the standard library, glibc, Eigen or the compiler starts with one of them
//     (tests/generated_code/hostile_names_test.sh checks the macros of both dialects);
//   - prefix + spec name is injective: no prefix is a prefix of another one.
// The spec's spelling stays in comments, in the *_names arrays and in Model::name.
#include <string>

namespace pcdgen {

inline std::string system_namespace(const std::string& system) { return "pcdgen_sys_" + system; }
inline std::string parameter_field(const std::string& name) { return "p_" + name; }   // Params::p_m
inline std::string gain_field(const std::string& name) { return "g_" + name; }        // Gains::g_ks
inline std::string coordinate_local(const std::string& name) { return "q_" + name; }  // q_theta = q(3)
inline std::string velocity_local(const std::string& name) { return "dq_" + name; }   // dq_dtheta = dq(3)
// The entries of v = [νs; ṙ] are not spec names: generated locals, v0 = v(0), like t0.
inline std::string admissible_velocity_local(unsigned i) { return "v" + std::to_string(i); }
// The entries of the input vector u, likewise: u0 = u(0).
inline std::string input_local(unsigned i) { return "u" + std::to_string(i); }
// And of the accelerations v̇ (the traction terms): a0 = dv(0).
inline std::string acceleration_local(unsigned i) { return "a" + std::to_string(i); }
// And of a given projected force g (eq. 12) added to Sᵀτ: g0 = g(0).
inline std::string projected_force_local(unsigned i) { return "g" + std::to_string(i); }
// And of the stored inverse pivots 1/H_ii (ParameterTerms::inverse_pivot): h0 = c.inverse_pivot(0).
inline std::string inverse_pivot_local(unsigned i) { return "h" + std::to_string(i); }
// And of the given sin and cos of angle k (Model::angles[k]): sin0 = trig.sin(0), cos0 = trig.cos(0).
inline std::string angle_sin_local(unsigned k) { return "sin" + std::to_string(k); }
inline std::string angle_cos_local(unsigned k) { return "cos" + std::to_string(k); }

}  // namespace pcdgen
