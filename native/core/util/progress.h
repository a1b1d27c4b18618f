// Progress reporting and cancellation for long core calls.
//
// The callback runs only on the thread that called into the core (never inside a TBB worker),
// so a binding may take the Python GIL in it. It returns false to cancel; report() then throws
// Cancelled, which unwinds the call before any result is handed back.
#pragma once

#include <functional>
#include <string_view>

#include "core/util/errors.h"

namespace corrode {

class Progress {
 public:
  // fraction in [0, 1] of the whole call; stage names the step ("curvature", "accessibility", ...).
  using Callback = std::function<bool(double fraction, std::string_view stage)>;

  Progress() = default;
  explicit Progress(Callback callback) : callback_(std::move(callback)) {}

  // Reports fraction of the call's whole work. Throws Cancelled when the callback says stop.
  void report(double fraction, std::string_view stage) {
    if (callback_ && !callback_(fraction, stage)) throw Cancelled();
  }

  // A sub-range [begin, end) of this call's fraction, for a stage inside a larger call.
  class Span {
   public:
    Span(Progress& progress, double begin, double end, std::string_view stage)
        : progress_(progress), begin_(begin), end_(end), stage_(stage) {}
    void report(double local_fraction) {
      progress_.report(begin_ + (end_ - begin_) * local_fraction, stage_);
    }
    Progress& progress() { return progress_; }
    double begin() const { return begin_; }
    double end() const { return end_; }
    std::string_view stage() const { return stage_; }
    // The first `fraction` of this span, and the rest, for a stage done in two passes (their
    // shared ends exactly this span's); the part from fraction `from` to `to`, for one in parts.
    Span head(double fraction) const { return {progress_, begin_, at(fraction), stage_}; }
    Span tail(double fraction) const { return {progress_, at(fraction), end_, stage_}; }
    Span part(double from, double to) const { return {progress_, at(from), at(to), stage_}; }

   private:
    double at(double fraction) const { return begin_ + (end_ - begin_) * fraction; }
    Progress& progress_;
    double begin_, end_;
    std::string_view stage_;
  };

 private:
  Callback callback_;
};

}  // namespace corrode
