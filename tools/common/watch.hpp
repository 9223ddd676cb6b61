#pragma once

/** @file
 * The live view of hammer-live and hammer-ros2 (`--foxglove HOST:PORT`,
 * docs/live.md "Watching live"): a FoxgloveServer with four channels, and
 * the page of its own that the same server serves at `http://HOST:PORT/`.
 *
 *     BodyRouter ──frame──> WatchBank ──> the body's bank ──scores()──┐
 *                                │                                    ├──> Watch ──> FoxgloveServer ──>
 * Foxglove └─ the skeleton ─────────────────────┤                              ──> the page events ──>
 * Watch::sink() ───────────────────────────────────────┘
 *
 * Channels (JSON messages, each with its JSON Schema):
 * - `/hammer/scene` (`foxglove.SceneUpdate`): per frame, one entity per body,
 *   id `body/<id>` in frame `camera`: a sphere per tracked joint, the bones
 *   as a line list, the body's id as a text; a deletion of the entity when
 *   the body is retired. Foxglove's 3D panel draws it.
 * - `/hammer/confidences` (`hammer.Confidences`): per body and frame,
 *   `{"body":0,"time":1.5,"pairs":{"<pair>":score,...}}`, the scores of
 *   live::BodyBank::scores(); Foxglove's Plot panel plots
 *   `/hammer/confidences{body==0}.pairs.<pair>`.
 * - `/hammer/events` (`hammer.Event`): one message per line that
 *   `--events` writes (live::JsonLinesSink), the same text; `latency_ms` is
 *   measured when each is formatted.
 * - `/hammer/view` (`hammer.View`): every body as last seen (joints, bones,
 *   scores) in one message, at most every kViewPeriod of arrival time: what
 *   the page draws. Why a channel of its own: a browser that receives a
 *   message per body and frame (240 a second for four bodies) spends a
 *   large part of a core on them alone; ten a second say as much to a
 *   person watching.
 * The message timestamps are the frames' own clock, in nanoseconds.
 *
 * Nothing is formatted for a channel nobody subscribed to.
 *
 * Thread safety: banks(), sink() and the banks they make run on the
 * router's thread (as BodyBank and EventSink); the server's own thread does
 * the rest (FoxgloveServer).
 */

#include <chrono>
#include <cstdint>
#include <iosfwd>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <hammer/live/events.hpp>
#include <hammer/live/router.hpp>
#include <hammer/skeleton/skeleton.hpp>

#include "foxglove_server.hpp"

namespace HAMMER {
namespace tools {

/** The page's files (HTML, CSS, JavaScript), as the server serves them. */
std::map<std::string, HttpResource> watchPage();

/**
 * The closing line of the live view, after @p prefix: "live view: N viewers,
 * M messages sent, K dropped (slow viewers), R page requests".
 */
void writeWatchSummary(std::ostream& text, const std::string& prefix, const FoxgloveStats& stats);

/** The live view (see the file comment). */
class Watch {
 public:
  /**
   * Starts the server of @p options, with the page's files added to its
   * resources and the four channels advertised.
   * @throws Error if the address cannot be bound
   */
  explicit Watch(FoxgloveOptions options);
  ~Watch();
  Watch(const Watch&) = delete;
  Watch& operator=(const Watch&) = delete;

  /** Banks of @p inner that also show each frame and their scores. The watch must outlive them. */
  live::BankFactory banks(const live::BankFactory& inner);
  /** Shows every event and retirement (add it to the program's FanoutSink). */
  live::EventSink& sink();

  /** Called by the banks of banks(): the body's skeleton, before its bank runs. */
  void skeleton(const live::Frame& frame);
  /** Called by the banks of banks(): the bank's scores, after it ran on @p frame. */
  void scores(const live::Frame& frame, const live::BodyBank& bank);

  /** Closes every connection once its messages are out (FoxgloveServer::finish). */
  void finish();
  FoxgloveServer& server() { return server_; }
  const FoxgloveServer& server() const { return server_; }
  /** "ws://HOST:PORT (Foxglove), http://HOST:PORT/ (the page)". */
  std::string describe() const;

  /** The JSON Schemas of the channels (docs/live.md shows them). */
  static const char* const kSceneSchema;
  static const char* const kConfidencesSchema;
  static const char* const kEventSchema;
  static const char* const kViewSchema;
  /** The shortest time between two snapshots on /hammer/view. */
  static constexpr std::chrono::milliseconds kViewPeriod{100};

 private:
  class Sink;
  // A body as /hammer/view shows it: its last skeleton and scores, as JSON members.
  struct BodyView {
    double time = 0;
    std::string skeleton;  // "joints":[...],"bones":[...]
    std::string pairs;     // {...}
  };
  void viewSkeleton(const skeleton::Skeleton& s, BodyView& view);
  void publishView(const live::Frame& frame);
  /** Publishes format() on @p channel, stamped @p time (s), if anybody subscribed to it. */
  template <typename Format>
  void publish(std::uint32_t channel, double time, const Format& format);
  void deleteBody(std::int64_t body, double time);

  FoxgloveServer server_;
  std::uint32_t scene_, confidences_, events_, view_;
  std::map<std::int64_t, BodyView> views_;  // the bodies tracked, for /hammer/view
  live::Clock::time_point nextView_{};
  std::unique_ptr<Sink> sink_;
  std::vector<std::string> names_;
  std::vector<double> values_;
};

}  // namespace tools
}  // namespace HAMMER
