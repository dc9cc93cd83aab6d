#pragma once
// A time-stamped command table: rows [t, u_1 .. u_m], held or linearly interpolated between rows.
// Drives the `open_loop` UAV controller (u = [T, Omega_B]) and the `open_loop` UGV driver
// (u = [v, omega]); used for dynamics validation and scripted experiments.
#include <span>
#include <string>
#include <vector>

#include "conisim/core/fields.hpp"

namespace conisim {

enum class Interpolation { hold, linear };
inline constexpr EnumLabel<Interpolation> kInterpolationLabels[] = {{Interpolation::hold, "hold"},
                                                                    {Interpolation::linear, "linear"}};
inline std::span<const EnumLabel<Interpolation>> enum_labels(Interpolation) { return kInterpolationLabels; }

struct CommandSchedule {
  Interpolation interpolation = Interpolation::hold;
  std::vector<std::vector<double>> commands;  // rows [t (s), u...]; t strictly increasing, first row's t >= 0

  template <class A> void visit(A& a) {
    a("interpolation", interpolation, "", Check::any());
    a("commands", commands, "[s, ...]", Check::any());
  }
  /// Throws ValidationError unless every row has 1 + width values and times increase.
  void validate(int width) const;
  /// Command at time t written to out[0..width); before the first row the first row holds, after
  /// the last the last row holds. No allocation.
  void eval(double t, double* out, int width) const;
};

}  // namespace conisim
