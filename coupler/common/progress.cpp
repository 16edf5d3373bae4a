#include "progress.hpp"

#include "run_directory.hpp"

#include <cstdio>
#include <unistd.h>

namespace mush {

std::string format_duration(double s) {
    if (!(s >= 0) || s > 1e8)
        return "--:--:--";
    long t = static_cast<long>(s + 0.5);
    char buf[32];
    std::snprintf(buf, sizeof buf, "%02ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
    return buf;
}

Progress::Progress(std::string label, double total, std::string unit, Log* log, double interval)
    : label_(std::move(label)), unit_(std::move(unit)), total_(total), start_(wall_seconds()),
      interval_(interval), tty_(::isatty(STDERR_FILENO) != 0), log_(log) {}

void Progress::update(double done, const std::string& detail) {
    done_ = done;
    double now = wall_seconds();
    double min_gap = tty_ ? 0.2 : interval_;
    if (now - last_print_ < min_gap && done < total_)
        return;
    last_print_ = now;
    double elapsed = now - start_;
    double rate = elapsed > 0 ? done / elapsed : 0.0;
    double eta = rate > 0 ? (total_ - done) / rate : -1.0;
    double pct = total_ > 0 ? 100.0 * done / total_ : 100.0;
    char buf[512];
    std::snprintf(buf, sizeof buf, "%s %5.1f%%  %.4g %s/s  elapsed %s  ETA %s%s%s", label_.c_str(),
                  pct, rate, unit_.c_str(), format_duration(elapsed).c_str(),
                  format_duration(eta).c_str(), detail.empty() ? "" : "  ", detail.c_str());
    if (tty_) {
        std::fprintf(stderr, "\r%s\033[K", buf);
        std::fflush(stderr);
    } else {
        std::fprintf(stderr, "%s\n", buf);
    }
    if (log_ && !tty_)
        log_->line(buf);
}

void Progress::finish() {
    if (finished_)
        return;
    finished_ = true;
    if (done_ < total_) { // the closing line, unless the last update already said 100%
        last_print_ = -1e300;
        update(total_);
    }
    if (tty_)
        std::fprintf(stderr, "\n");
}

} // namespace mush
