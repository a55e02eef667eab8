#pragma once
// A timing wheel: items (pair or sphere indices) filed under the step at which they are due.
// An item can be filed more than once (when it is brought forward); only the entry whose step
// matches the item's current due step counts, so every item is handled at most once per step.
// Items due kFine or more steps ahead are filed under the multiple of kCoarse at or before
// their step (tested a little early, never late): filing then writes to a few dozen slots
// whose ends stay in cache, instead of scattering over all of them.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

namespace rodbead {

class TimingWheel {
public:
  // A power of two. Every item is tested at least once per kHorizon steps, so a short horizon
  // costs (items / kHorizon) tests per step whatever the bounds say: at 2.5 us with 256 slots
  // that was about half of the flock's pair tests (97 per step; 67 with 1024 slots). A longer
  // horizon also widens the riders' allowance (gravity over the horizon, neighbour_list.hpp):
  // 4096 slots gave no fewer tests than 1024 (68 per step).
  static constexpr std::int64_t kSlots = 1024;
  static constexpr std::int64_t kHorizon = kSlots - 1; // longest wait, in steps
  static constexpr std::int64_t kFine = 16, kCoarse = 8;
  static constexpr std::size_t kAhead = 8; // entries prefetched ahead in for_due

  // Every one of `items` from `first` on due at step `now`, those before it off the wheel.
  void reset(std::size_t items, std::int64_t now, std::size_t first = 0) {
    clear(items);
    for (std::size_t i = first; i < items; ++i)
      file(std::int32_t(i), now);
  }
  // Files each of `items` under due(item), a step in [now, now + kHorizon] (when the items are
  // renumbered: a rebuilt neighbour list keeps the schedules of the pairs it had).
  template <class F> void refile(std::size_t items, std::int64_t now, F due) {
    clear(items);
    for (std::size_t i = 0; i < items; ++i)
      file(std::int32_t(i), std::clamp(due(i), now, now + kHorizon));
  }
  // Starts loading the due step of `item`.
  void prefetch(std::int32_t item) const { __builtin_prefetch(&due_step_[std::size_t(item)]); }
  // The step at which `item` is due.
  std::int64_t due_step(std::int32_t item) const { return due_step_[std::size_t(item)]; }
  // Takes `item` off the wheel (its entries become stale) until it is brought forward again.
  void cancel(std::int32_t item) { due_step_[std::size_t(item)] = INT64_MAX; }
  // Files `item` under step `step` if that is earlier than its current due step.
  void bring_forward(std::int32_t item, std::int64_t step) {
    if (due_step_[std::size_t(item)] > step)
      file(item, step);
  }
  // The same for the step `steps` after `now`, clamped and rounded as in for_due.
  void bring_forward(std::int32_t item, std::int64_t now, std::int64_t steps) {
    bring_forward(item, due(now, steps));
  }
  // Calls wait(item) for every item due at `now`; wait returns the steps until the item's next
  // test (clamped to [1, kHorizon]). Returns the number of items handled.
  // `prefetch(item)` is called for the item kAhead entries further on, to start loading what
  // wait(item) will read: the items are scattered in memory, and their loads' latency is much of
  // the cost of a test. (Prefetching also what an item's record points to, half as far ahead,
  // was measured slower: it loads the record early instead.)
  template <class F, class P> std::uint64_t for_due(std::int64_t now, F wait, P prefetch) {
    std::swap(scratch_, slots_[std::size_t(now & (kSlots - 1))]);
    std::uint64_t handled = 0;
    const std::size_t count = scratch_.size();
    for (std::size_t k = 0; k < count; ++k) {
      if (k + kAhead < count) {
        __builtin_prefetch(&due_step_[std::size_t(scratch_[k + kAhead])]);
        prefetch(scratch_[k + kAhead]);
      }
      const std::int32_t item = scratch_[k];
      if (due_step_[std::size_t(item)] != now)
        continue; // a stale entry: the item was brought forward or already handled
      ++handled;
      file(item, due(now, wait(item)));
    }
    scratch_.clear();
    return handled;
  }

private:
  static std::int64_t due(std::int64_t now, std::int64_t steps) {
    steps = steps < 1 ? 1 : steps > kHorizon ? kHorizon : steps;
    return steps < kFine ? now + steps : (now + steps) & ~(kCoarse - 1);
  }
  // Empty slots, and `items` items none of which is on the wheel.
  void clear(std::size_t items) {
    slots_.resize(kSlots);
    for (auto& slot : slots_)
      slot.clear();
    due_step_.assign(items, INT64_MAX);
  }
  void file(std::int32_t item, std::int64_t step) {
    due_step_[std::size_t(item)] = step;
    slots_[std::size_t(step & (kSlots - 1))].push_back(item);
  }
  std::vector<std::vector<std::int32_t>> slots_;
  std::vector<std::int64_t> due_step_;
  std::vector<std::int32_t> scratch_;
};

// Steps until a gap can close at `closing` mm per step (a double, so huge gaps do not overflow).
inline std::int64_t steps_to_close(double gap, double closing) {
  const double steps = gap / closing;
  return steps >= double(TimingWheel::kHorizon) ? TimingWheel::kHorizon : std::int64_t(steps);
}

// Steps until a gap g(n) >= gap + rate n - accel n^2 / 2 can reach zero (gap >= 0, accel >= 0;
// rate > 0 opens the gap; per step and per step squared): the floor of the bound's positive root,
// written so that neither branch subtracts nearly equal numbers.
inline std::int64_t steps_to_reach(double gap, double rate, double accel) {
  if (!(gap > 0))
    return 0;
  const double root = std::sqrt(rate * rate + 2 * accel * gap);
  if (rate > 0)
    return accel > 0 ? steps_to_close(rate + root, accel) : TimingWheel::kHorizon;
  return steps_to_close(2 * gap, root - rate);
}

} // namespace rodbead
