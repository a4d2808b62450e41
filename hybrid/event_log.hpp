/// What a hybrid run records: every event with the state before and after it (SciML's
/// save_positions), the segments between events, and optional dense samples.
///
/// The states and constants of events and segments are stored inline (RecordVec: at most
/// kRecordCapacity entries, no heap block per vector), so a run allocates only its record arrays;
/// the simulator rejects a mode whose state or constants are longer (std::length_error). Readers
/// pass them where a `const Vec&` is taken (Eigen converts).
#pragma once
#include <string>
#include <vector>

#include "hybrid/hybrid_system.hpp"
#include "hybrid/time_point.hpp"

namespace vibrocoat::hybrid {

/// The longest state or constants vector a record keeps (the drum's flight: 5 states, 7 constants).
inline constexpr int kRecordCapacity = 8;
using RecordVec = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kRecordCapacity, 1>;

struct EventRecord {
  TimePoint t;
  std::string name;  // "start", "end", or the reset's event name (for outputs)
  int kind = kStartEvent;  // kStartEvent, kEndEvent or the model's event id (for decisions)
  int guard = -1;    // the guard that fired, -1 for start/end/admission events
  int mode_before = 0, mode_after = 0;
  RecordVec x_before, p_before, x_after, p_after;  // empty unless SimulatorOptions::keep_states
  bool ambiguous = false;
  bool continues = false;  // a further event of the previous record's reset (same instant)
};

/// A maximal piece of the run in one mode with constant p.
struct Segment {
  int mode = 0;
  RecordVec p;
  TimePoint start;
};

struct Sample {
  TimePoint t;
  int segment = 0;  // index into Trajectory::segments
  Vec x;
};

struct Trajectory {
  std::vector<EventRecord> events;
  std::vector<Segment> segments;
  std::vector<Sample> samples;
  int final_mode = 0;
  Vec final_x, final_p;
  TimePoint final_t;
};

}  // namespace vibrocoat::hybrid
