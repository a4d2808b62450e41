/// What a hybrid run records: every event with the state before and after it (SciML's
/// save_positions), the segments between events, and optional dense samples.
#pragma once
#include <string>
#include <vector>

#include "hybrid/hybrid_system.hpp"
#include "hybrid/time_point.hpp"

namespace vibrocoat::hybrid {

struct EventRecord {
  TimePoint t;
  std::string name;  // "start", "end", or the reset's event name (for outputs)
  int kind = kStartEvent;  // kStartEvent, kEndEvent or the model's event id (for decisions)
  int guard = -1;    // the guard that fired, -1 for start/end/admission events
  int mode_before = 0, mode_after = 0;
  Vec x_before, p_before, x_after, p_after;
  bool ambiguous = false;
  bool continues = false;  // a further event of the previous record's reset (same instant)
};

/// A maximal piece of the run in one mode with constant p.
struct Segment {
  int mode = 0;
  Vec p;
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
