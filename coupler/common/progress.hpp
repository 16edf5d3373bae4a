#pragma once
// Progress of a long run: on a terminal one self-overwriting line with percentage, rate and ETA;
// otherwise (CI, redirected output) a plain line every `log_interval_s` seconds.
#include <string>

namespace mush {

class Log;

class Progress {
  public:
    Progress(std::string label, double total, std::string unit = "steps", Log* log = nullptr,
             double log_interval_s = 10.0);
    void update(double done) { update(done, std::string()); }
    // `detail` (e.g. a convergence measure) is appended to the line.
    void update(double done, const std::string& detail);
    void finish();

  private:
    std::string label_, unit_;
    double total_, start_, last_print_ = -1e300, interval_;
    bool tty_;
    bool finished_ = false;
    Log* log_;
    double done_ = 0;
};

std::string format_duration(double seconds);

} // namespace mush
