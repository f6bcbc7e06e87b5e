#include "sweeps/progress_reporter.hpp"

#include <cmath>
#include <ostream>

#include <fmt/format.h>

#include "sweeps/remaining_time.hpp"

namespace ctrlsweep {
namespace {

double seconds(std::chrono::steady_clock::duration d) { return std::chrono::duration<double>(d).count(); }

// Points left over the overall rate so far.
double plain_eta(std::int64_t done, std::int64_t total, double elapsed) {
  const double rate = elapsed > 0 ? static_cast<double>(done) / elapsed : 0.0;
  return rate > 0 ? static_cast<double>(total - done) / rate : NAN;
}

}  // namespace

std::string format_duration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  const auto total = static_cast<long long>(std::llround(s));
  const long long days = total / 86400, h = total / 3600 % 24, m = total / 60 % 60, sec = total % 60;
  if (days > 0) return fmt::format("{} d {}:{:02}:{:02}", days, h, m, sec);
  return fmt::format("{}:{:02}:{:02}", h, m, sec);
}


std::string ProgressReporter::bar_line(std::int64_t done, std::int64_t total, std::int64_t failed, double elapsed) {
  return bar_line(done, total, failed, elapsed, plain_eta(done, total, elapsed));
}

double RecentRate::update(std::int64_t done, double elapsed) {
  if (elapsed - start_time_ >= window_) {
    rate_ = static_cast<double>(done - start_done_) / (elapsed - start_time_);
    start_done_ = done;
    start_time_ = elapsed;
  }
  if (rate_ >= 0.0) return rate_;
  return elapsed > 0 ? static_cast<double>(done) / elapsed : 0.0;
}

std::string ProgressReporter::bar_line(std::int64_t done, std::int64_t total, std::int64_t failed, double elapsed,
                                       double eta, double shown_rate) {
  constexpr int kWidth = 30;
  const double fraction = total > 0 ? static_cast<double>(done) / static_cast<double>(total) : 1.0;
  const int filled = static_cast<int>(std::floor(fraction * kWidth));
  const double rate = shown_rate >= 0.0 ? shown_rate : elapsed > 0 ? static_cast<double>(done) / elapsed : 0.0;
  std::string line = fmt::format("[{}{}] {:5.1f}%  {}/{}  {:.0f} pt/s  ETA {}", std::string(filled, '#'),
                                 std::string(kWidth - filled, '-'), 100.0 * fraction, done, total, rate,
                                 format_duration(eta));
  if (failed > 0) line += fmt::format("  {} failed", failed);
  return line;
}

ProgressReporter::ProgressReporter(std::ostream& out, std::string sweep, std::int64_t to_do, ProgressOptions options)
    : out_(out), sweep_(std::move(sweep)), to_do_(to_do), options_(options),
      started_(std::chrono::steady_clock::now()), last_(started_) {}

double ProgressReporter::eta(std::int64_t done, double elapsed) const {
  return options_.remaining != nullptr ? options_.remaining->seconds_left(elapsed) : plain_eta(done, to_do_, elapsed);
}

void ProgressReporter::draw(std::int64_t done, std::int64_t failed, double elapsed) {
  const double rate = rate_.update(done, elapsed);
  if (options_.terminal) {
    out_ << "\r" << sweep_ << " " << bar_line(done, to_do_, failed, elapsed, eta(done, elapsed), rate) << "\x1b[K"
         << std::flush;
  } else {
    out_ << fmt::format("ctrlsweep: {}: {}/{} points ({:.1f}%), {:.0f} pt/s, elapsed {}, ETA {}, {} failed\n", sweep_,
                        done, to_do_, to_do_ > 0 ? 100.0 * static_cast<double>(done) / static_cast<double>(to_do_) : 100.0,
                        rate, format_duration(elapsed), format_duration(eta(done, elapsed)), failed)
         << std::flush;
  }
  drawn_ = true;
}

void ProgressReporter::update(std::int64_t done, std::int64_t failed) {
  const auto now = std::chrono::steady_clock::now();
  const double interval = options_.terminal ? options_.redraw_interval : options_.log_interval;
  if (seconds(now - last_) < interval) return;
  last_ = now;
  draw(done, failed, seconds(now - started_));
}

void ProgressReporter::finish(std::int64_t done, std::int64_t failed) {
  if (options_.terminal) {
    draw(done, failed, seconds(std::chrono::steady_clock::now() - started_));
    out_ << "\n" << std::flush;
  }
}

}  // namespace ctrlsweep
