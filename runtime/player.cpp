// Player loop (see player.h): one worker thread runs FrameSource::produce one frame ahead of
// the renderer; buffers are swapped, never copied, between the two threads. It plays the
// per-frame reconstruction of chapter 6 (marker-driven deformation) but sees only positions.
#include "runtime/player.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <exception>
#include <mutex>
#include <thread>
#include <utility>

#include "core/mesh.h"

namespace boneless::runtime {
namespace {

using Clock = std::chrono::steady_clock;
double ms_between(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

// Produces one requested frame at a time on its own thread.
class Producer {
 public:
  explicit Producer(FrameSource& source) : source_(source), thread_([this] { loop(); }) {}
  ~Producer() {
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
    }
    cv_.notify_all();
    thread_.join();
  }

  void request(std::size_t frame) {
    {
      std::lock_guard lock(mutex_);
      request_ = frame;
    }
    cv_.notify_all();
  }

  // Waits for the requested frame and swaps it into `out`; returns its index and produce time.
  std::size_t take(SourceFrame& out, double& produce_ms) {
    std::unique_lock lock(mutex_);
    cv_.wait(lock, [this] { return ready_ || error_; });
    if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
    std::swap(out, ready_frame_);
    ready_ = false;
    produce_ms = ready_ms_;
    return ready_index_;
  }

 private:
  void loop() {
    SourceFrame work;
    for (;;) {
      std::size_t frame;
      {
        std::unique_lock lock(mutex_);
        cv_.wait(lock, [this] { return stop_ || request_.has_value(); });
        if (stop_) return;
        frame = *request_;
        request_.reset();
      }
      const auto t0 = Clock::now();
      std::exception_ptr error;
      try {
        source_.produce(frame, work);
      } catch (...) {
        error = std::current_exception();
      }
      const double ms = ms_between(t0, Clock::now());
      {
        std::lock_guard lock(mutex_);
        if (error) {
          error_ = error;
        } else {
          std::swap(work, ready_frame_);
          ready_index_ = frame;
          ready_ms_ = ms;
          ready_ = true;
        }
      }
      cv_.notify_all();
    }
  }

  FrameSource& source_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::optional<std::size_t> request_;
  SourceFrame ready_frame_;
  std::size_t ready_index_ = 0;
  double ready_ms_ = 0;
  bool ready_ = false, stop_ = false;
  std::exception_ptr error_;
  std::thread thread_;  // last: starts after the members it uses exist
};

}  // namespace

Player::Player(Renderer& renderer, FrameSource& source, PlayerOptions options)
    : renderer_(renderer), source_(source), options_(std::move(options)) {}

void Player::handle_key(Key key) {
  switch (key) {
    case Key::kSpace:
      paused_ = !paused_;
      rebase_ = true;
      break;
    case Key::kRight:
    case Key::kPeriod:
      paused_ = true;
      step_ = true;
      break;
    case Key::kR:
    case Key::kHome: restart_ = true; break;
    case Key::kPlus:
      options_.speed = std::min(options_.speed * 2.0, 16.0);
      rebase_ = true;
      break;
    case Key::kMinus:
      options_.speed = std::max(options_.speed / 2.0, 1.0 / 16.0);
      rebase_ = true;
      break;
    case Key::kM: renderer_.options().markers = !renderer_.options().markers; break;
    case Key::kW:
      if (renderer_.wireframe_supported()) renderer_.options().wireframe = !renderer_.options().wireframe;
      break;
    case Key::kEscape:
    case Key::kQ: quit_ = true; break;
  }
}

std::string Player::overlay_text(const FrameStats& last) const {
  char buf[512];
  if (options_.overlay == PlayerOptions::Overlay::kNone) return "";
  if (options_.overlay == PlayerOptions::Overlay::kCaption) {
    const double rate = source_.frame_rate() > 0 ? source_.frame_rate() : 30.0;
    std::snprintf(buf, sizeof buf, "frame %zu/%zu  %.2f s", last.frame, source_.frame_count(), double(last.frame) / rate);
    const std::string label = source_.frame_label(last.frame);
    return label.empty() ? std::string(buf) : std::string(buf) + "  (" + label + ")";
  }
  std::snprintf(buf, sizeof buf,
                "frame %zu/%zu  speed %.3gx%s\n"
                "source %.1f  wait %.1f  normals %.1f  render %.1f ms\n"
                "frame %.1f ms (%.1f fps)  dropped %zu\n"
                "space pause  > step  R restart  +/- speed  M markers  W wire",
                last.frame, source_.frame_count(), options_.speed, paused_ ? "  [paused]" : "", smoothed_[0],
                smoothed_[1], smoothed_[2], smoothed_[3], smoothed_[4],
                smoothed_[4] > 0 ? 1000.0 / smoothed_[4] : 0.0, dropped_total_);
  return buf;
}

PlaybackSummary Player::run() {
  const std::size_t count = source_.frame_count();
  const std::size_t first = std::min(options_.first_frame, count);
  const std::size_t end = std::min(options_.end_frame, count);
  if (first >= end) return summarize({}, 0);
  range_ = end - first;
  const double rate = source_.frame_rate() > 0 ? source_.frame_rate() : 30.0;

  Camera camera;
  Producer producer(source_);
  SourceFrame current, discard;
  double produce_ms = 0;
  producer.request(first);
  bool outstanding = true;

  const BoundingBox bounds = source_.bounds();
  bool framed = options_.camera.has_value();
  if (framed) camera = *options_.camera;
  if (!bounds.empty()) {
    renderer_.set_ground_height(bounds.min.y());
    if (!framed) camera = Camera::framing(bounds, 0.5f, 0.3f), framed = true;
  }

  Clock::time_point play_start = Clock::now(), last_shown = play_start, run_start = play_start;
  std::size_t base_frame = first;
  bool have_frame = false;
  std::size_t pending_drop = 0;
  auto due = [&](std::size_t f) {
    const double s = static_cast<double>(f - std::min(f, base_frame)) / (rate * options_.speed);
    return play_start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
  };

  while (!quit_) {
    for (Key k : renderer_.poll_events(camera)) handle_key(k);
    if (quit_ || renderer_.should_close()) break;
    if (options_.max_frames && shown_ >= options_.max_frames) break;

    if (restart_) {
      restart_ = false;
      if (outstanding) {
        producer.take(discard, produce_ms);  // the frame in flight is not shown
        outstanding = false;
      }
      producer.request(first);
      outstanding = true;
      rebase_ = true;
      base_frame = first;
    }
    if (paused_ && !step_) {
      // Keep the window alive (camera interaction, overlay) on the frame shown last.
      if (have_frame) {
        renderer_.set_overlay_text(!stats_.empty() ? overlay_text(stats_.back()) : "");
        renderer_.draw(current.positions, current.markers, camera);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(15));
      rebase_ = true;
      continue;
    }
    if (!outstanding) break;  // the range ended

    FrameStats st;
    const auto t_wait = Clock::now();
    const std::size_t frame = producer.take(current, produce_ms);
    outstanding = false;
    st.wait_ms = ms_between(t_wait, Clock::now());
    st.source_ms = produce_ms;
    st.source_timings = current.timings_ms;
    st.frame = frame;
    st.dropped = pending_drop;
    pending_drop = 0;
    if (!framed) {
      camera = Camera::framing(bounding_box(current.positions), 0.5f, 0.3f);
      framed = true;
    }
    if (options_.follow) {
      const BoundingBox box = bounding_box(current.positions);
      const bool first_follow = follow_height_ <= 0;
      if (first_follow) follow_height_ = std::max(box.max.y() - box.min.y(), 0.25f * box.diagonal());
      camera.follow(box, follow_height_, options_.follow_fill, first_follow ? 1.0f : 0.15f);
    }
    // The first frames pay for lavapipe compiling its shader variants (a few hundred ms): the
    // schedule starts after them instead of running behind from the first frame on.
    if (options_.real_time && shown_ < options_.warmup_frames) rebase_ = true;
    if (rebase_) {
      play_start = Clock::now();
      base_frame = frame;
      rebase_ = false;
    }

    // Ask for the next frame before rendering this one, skipping frames we are late for.
    std::size_t next = frame + 1;
    if (options_.real_time && !paused_) {
      const double behind_s = std::chrono::duration<double>(Clock::now() - due(next)).count();
      if (behind_s > 0.5 / rate) {
        const std::size_t skip = static_cast<std::size_t>(behind_s * rate * options_.speed);
        next += skip;
        pending_drop = skip;
      }
    }
    if (next >= end) {
      pending_drop = 0;
      if (options_.loop) {
        next = first;
        rebase_ = true;
      }
    }
    if (next < end) {
      producer.request(next);
      outstanding = true;
    }

    // Render now, show at the due time: the renderer holds the finished frame back until then
    // (present_not_before), so a frame may take up to the rest of this period plus the next one
    // before it is late, and it is never shown early.
    if (options_.real_time) renderer_.present_not_before(due(frame));
    if (options_.overlay != PlayerOptions::Overlay::kNone) {
      FrameStats shown = stats_.empty() ? st : stats_.back();  // timings known so far
      shown.frame = frame;
      renderer_.set_overlay_text(overlay_text(shown));
    }
    const FrameTimings ft = renderer_.draw(current.positions, current.markers, camera);
    // The display slot of this frame ends when the next one is due: drawn (submitted and
    // presented) after that, the previous frame stayed on screen one period too long.
    if (options_.real_time && !paused_ && !step_ && Clock::now() > due(frame + 1)) st.late = true;
    st.normals_ms = ft.normals_ms;
    st.render_ms = ft.total_ms - ft.normals_ms - ft.present_wait_ms;  // holding back is not rendering
    st.present_wait_ms = ft.present_wait_ms;
    if (!ft.presented) std::this_thread::sleep_for(std::chrono::milliseconds(10));  // minimised
    have_frame = true;

    if (options_.on_frame) {
      const auto t_out = Clock::now();
      options_.on_frame(frame, renderer_.read_pixels());
      st.output_ms = ms_between(t_out, Clock::now());
    }
    const auto now = Clock::now();
    st.total_ms = ms_between(last_shown, now);
    st.due_ms = ms_between(play_start, due(frame));
    st.shown_ms = ms_between(play_start, now);
    last_shown = now;
    if (stats_.empty()) run_start = now - std::chrono::duration_cast<Clock::duration>(
                                              std::chrono::duration<double, std::milli>(st.total_ms));
    dropped_total_ += st.dropped + (st.late ? 1 : 0);
    const double values[5] = {st.source_ms, st.wait_ms, st.normals_ms, st.render_ms, st.total_ms};
    for (int i = 0; i < 5; ++i) smoothed_[i] = stats_.empty() ? values[i] : 0.9 * smoothed_[i] + 0.1 * values[i];
    stats_.push_back(std::move(st));
    ++shown_;
    if (options_.on_progress) options_.on_progress(std::min(shown_, range_), range_);
    if (step_) step_ = false;
  }
  renderer_.finish();
  const double wall_s = std::chrono::duration<double>(last_shown - run_start).count();
  return summarize(stats_, wall_s, options_.warmup_frames);
}

}  // namespace boneless::runtime
