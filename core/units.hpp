#pragma once
// Unit conversions at the edges. Everything inside the engine is SI (m, N, kg, s, Pa); files and
// the command line speak mm, kN, MPa, GPa and g, with the unit in the name (MODEL.md preamble).

namespace ugm::units {

inline constexpr double metre_per_mm = 1e-3;
inline constexpr double newton_per_kN = 1e3;
inline constexpr double pascal_per_MPa = 1e6;
inline constexpr double pascal_per_GPa = 1e9;
inline constexpr double kg_per_g = 1e-3;

constexpr double mm_to_m(double mm) { return mm * metre_per_mm; }
constexpr double m_to_mm(double m) { return m / metre_per_mm; }
constexpr double kN_to_N(double kN) { return kN * newton_per_kN; }
constexpr double N_to_kN(double N) { return N / newton_per_kN; }
constexpr double MPa_to_Pa(double MPa) { return MPa * pascal_per_MPa; }
constexpr double Pa_to_MPa(double Pa) { return Pa / pascal_per_MPa; }
constexpr double GPa_to_Pa(double GPa) { return GPa * pascal_per_GPa; }
constexpr double Pa_to_GPa(double Pa) { return Pa / pascal_per_GPa; }
constexpr double g_to_kg(double g) { return g * kg_per_g; }
constexpr double kg_to_g(double kg) { return kg / kg_per_g; }

}  // namespace ugm::units
