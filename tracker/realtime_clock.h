// The real-time mode of `ldy track`: frames arrive on the input's clock (their
// time stamps), the tracker takes the newest frame whenever it is free, and a
// frame it had no time for is skipped. This is what a drone's computer lives
// with; an average frame rate hides a 400 ms stall, this does not.
#pragma once

#include <algorithm>
#include <limits>

namespace ldy::tracker {

class RealtimeClock {
 public:
  // Whether the tracker takes the frame arriving at arrival_s, given that the
  // next one arrives at next_arrival_s (infinity after the stream's last): it
  // does unless a newer frame has arrived by the time it is free.
  bool takes(double arrival_s, double next_arrival_s) const {
    return next_arrival_s > std::max(busy_until_s_, arrival_s);
  }
  // The tracker spent cost_s on the frame that arrived at arrival_s.
  void processed(double arrival_s, double cost_s) { busy_until_s_ = std::max(busy_until_s_, arrival_s) + cost_s; }
  // When the tracker is done with the last frame it took.
  double busy_until_s() const { return busy_until_s_; }
  // A new stream (sequence) starts: nothing is pending.
  void restart() { busy_until_s_ = -std::numeric_limits<double>::infinity(); }

 private:
  double busy_until_s_ = -std::numeric_limits<double>::infinity();
};

}  // namespace ldy::tracker
