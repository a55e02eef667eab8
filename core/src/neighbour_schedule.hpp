#pragma once
// The pair schedule of the neighbour list (see neighbour_list.hpp): template code of the hot loop.
#include <algorithm>
#include <cmath>

namespace rodbead {

namespace detail {

inline std::size_t wheel_slot(const NeighbourList& list, std::int64_t step) {
  return std::size_t(step) & (list.wheel.size() - 1); // the slot count is a power of two
}

// Steps until a pair with surface gap `gap` could touch, given per-step moves of at most D.
inline std::int64_t steps_until_possible_contact(const NeighbourList& list, double gap) {
  const double steps = gap * list.inverse_closing_per_step;
  const double horizon = double(list.wheel.size() - 1);
  return std::max<std::int64_t>(1, std::int64_t(std::min(steps, horizon)));
}

} // namespace detail

template <class F>
std::uint64_t for_touching_pairs(const Spheres& s, NeighbourList& list, F touching) {
  const bool reschedule_all = s.max_step_move > list.move_bound || list.step == 0;
  list.due.clear();
  if (reschedule_all) {
    // Margin: four times the fastest move now, and no less than the typical fastest move of
    // this system (list.typical_move: three times the plate's peak speed, per step), so that
    // ordinary fluctuations of the fastest sphere do not force a full pass.
    list.move_bound = std::max(4 * s.max_step_move, list.typical_move);
    ++list.full_passes;
    list.inverse_closing_per_step = 1 / (2 * list.move_bound);
    for (auto& slot : list.wheel)
      slot.clear();
    list.due.resize(list.pairs.size());
    for (std::size_t p = 0; p < list.pairs.size(); ++p)
      list.due[p] = std::int32_t(p);
  } else {
    std::swap(list.due, list.wheel[detail::wheel_slot(list, list.step)]);
  }
  for (const std::int32_t p : list.due) {
    const SpherePair& pair = list.pairs[p];
    double dx, dy, dz, d2;
    const double gap = pair_gap(s, pair, dx, dy, dz, d2);
    if (gap < 0)
      touching(pair, dx, dy, dz, d2);
    const std::int64_t wait = gap < 0 ? 1 : detail::steps_until_possible_contact(list, gap);
    list.wheel[detail::wheel_slot(list, list.step + wait)].push_back(p);
  }
  const std::uint64_t tests = list.due.size();
  if (!reschedule_all)
    list.due.clear();
  ++list.step;
  return tests;
}

} // namespace rodbead
