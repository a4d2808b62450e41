#include "hybrid/simulator.hpp"

#include <fmt/format.h>

#include <deque>
#include <stdexcept>
#include <utility>

namespace vibrocoat::hybrid {

Simulator::Simulator(const HybridSystem& system, Backend& backend, SimulatorOptions options)
    : system_(system), backend_(backend), options_(options) {}

namespace {

// A record keeps states and constants inline (event_log.hpp): a longer one cannot be logged.
void check_record_capacity(const HybridSystem& sys, int mode, const Vec& x, const Vec& p) {
  if (x.size() > kRecordCapacity || p.size() > kRecordCapacity)
    throw std::length_error(fmt::format(
        "mode '{}' has {} states and {} segment constants; the event log holds at most {} each "
        "(kRecordCapacity, hybrid/event_log.hpp)", sys.mode_name(mode), x.size(), p.size(),
        kRecordCapacity));
}

}  // namespace

Trajectory Simulator::run(int mode, const Vec& x0, const Vec& p0, TimePoint start,
                          TimePoint t_end, const StopPredicate& stop) const {
  const double T = system_.period();
  Trajectory traj;
  TimePoint t = start.rebased(T);
  Vec x = x0, p = p0;
  check_record_capacity(system_, mode, x, p);
  std::deque<double> recent;  // times of the last zeno_events events (s)
  Segment current{mode, p, t};  // the segment being integrated
  long segments = 1;            // segments so far (the current one included)

  const bool keep = options_.keep_trajectory;
  TrajectorySink* const out = options_.sink;
  EventRecord scratch;  // the record when the trajectory is not kept (reused: no allocation)
  long events = 0;
  int last_kind = kStartEvent;
  auto record = [&](const char* name, int kind, int guard, int mode_before, int mode_after,
                    const Vec& xb, const Vec& pb, const Vec& xa, const Vec& pa, bool ambiguous,
                    bool continues = false) {
    // Filled in place: no copy of its inline states.
    EventRecord& e = keep ? traj.events.emplace_back() : scratch;
    e.t = t;
    e.name = name;
    e.kind = kind;
    e.guard = guard;
    e.mode_before = mode_before;
    e.mode_after = mode_after;
    e.ambiguous = ambiguous;
    e.continues = continues;
    if (options_.keep_states || out) {
      e.x_before = xb; e.p_before = pb; e.x_after = xa; e.p_after = pa;
    }
    ++events;
    last_kind = kind;
    if (out) out->event(e);
    if (events > options_.max_events)
      throw NumericalError(fmt::format("more than {} events", options_.max_events), t.seconds(T));
    const double ts = t.seconds(T);
    recent.push_back(ts);
    if (static_cast<int>(recent.size()) > options_.zeno_events) recent.pop_front();
    if (static_cast<int>(recent.size()) == options_.zeno_events &&
        ts - recent.front() < options_.zeno_window)
      throw NumericalError(fmt::format("Zeno behaviour: {} events within {:g} s, last '{}' at "
                                       "t = {:.12g} s", options_.zeno_events,
                                       ts - recent.front(), name, ts), ts);
    return stop && stop(e);
  };
  // Applies a transition: logs its events, switches state (taking tr's); returns true if the run
  // must end.
  auto apply = [&](Transition& tr, int guard, const Vec& xb) {
    check_record_capacity(system_, tr.mode, tr.x, tr.p);
    bool end = tr.stop;
    int before = mode;
    bool continues = false;
    for (const auto& tag : tr.events) {
      end = record(tag.name.c_str(), tag.kind, guard, before, tag.mode_after, xb, p, tr.x, tr.p,
                   tag.ambiguous, continues) || end;
      continues = true;
      before = tag.mode_after;
    }
    if (mode != tr.mode || !tr.events.empty()) {
      current = {tr.mode, tr.p, t};
      ++segments;
      if (keep) traj.segments.push_back(current);
    }
    mode = tr.mode;
    x = std::move(tr.x);
    p = std::move(tr.p);
    return end;
  };

  if (keep) {
    traj.events.reserve(32);  // a short run's events without regrowth
    traj.segments.reserve(32);
    traj.segments.push_back(current);
  }
  bool done = record("start", kStartEvent, -1, mode, mode, x, p, x, p, false);
  if (!done) {
    Transition first = system_.admit(mode, t.tau, x, p);
    if (!first.events.empty()) {  // the admission's segment replaces the start's
      if (keep) traj.segments.pop_back();
      --segments;
    }
    done = apply(first, -1, x);  // x is read by the records before it is replaced
  }
  SampleGrid grid{options_.sample_dt};
  // Where the current segment's samples go; the sink captures one pointer (std::function's
  // small buffer: no allocation), made once.
  struct Current {
    int seg = 0;
    std::int64_t origin = 0;
    double T = 0;
    Trajectory* traj = nullptr;
    const Segment* segment = nullptr;
    TrajectorySink* out = nullptr;
    bool keep = true;
  } cur{0, 0, T, &traj, &current, out, keep};
  const SampleSink sink = [c = &cur](double tau, const Vec& xs) {
    const TimePoint ts = TimePoint{c->origin, tau}.rebased(c->T);
    if (c->out) c->out->sample(ts, *c->segment, xs);
    if (c->keep) c->traj->samples.push_back({ts, c->seg, xs});
  };
  while (!done) {
    const double tau_stop = t_end.tau_from(t.cycles, T);
    if (tau_stop <= t.tau) break;
    cur.seg = static_cast<int>(segments) - 1;
    cur.origin = t.cycles;
    const std::int64_t origin = t.cycles;
    SegmentResult r = backend_.advance(system_, mode, t.tau, x, p, tau_stop, grid, sink);
    t = TimePoint{origin, r.t}.rebased(T);
    if (r.guard < 0) {
      x = r.x;
      break;
    }
    Transition tr = system_.reset(mode, r.guard, t.tau, r.x, p);
    done = apply(tr, r.guard, r.x);
  }
  if (!done || last_kind != kEndEvent) {
    record("end", kEndEvent, -1, mode, mode, x, p, x, p, false);
  }
  traj.final_mode = mode;
  traj.final_x = x;
  traj.final_p = p;
  traj.final_t = t;
  return traj;
}

}  // namespace vibrocoat::hybrid
