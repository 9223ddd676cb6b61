#pragma once

/** @file
 * Attention: the A of HAMMER (paper, section III-A). Pairs declare the
 * resources they need (PairOptions::resources); when more pairs ask for a
 * resource than it can serve, an AttentionPolicy gives it, each step, to the
 * most salient requesters, saliency being a function of their confidence.
 * A pair that is not given every resource it asked for is skipped in that
 * step: it keeps its confidence and its pending prediction, and is reported
 * as skipped (PairStatus::Skipped, StepInfo::skippedPairs), not as failed.
 * See docs/attention.md.
 *
 *     step t:  confidences as of t-1 ──> saliency per request ──> policy per resource
 *                                                                     |
 *              pairs granted every resource they ask for run;  <──────+
 *              the others are skipped
 */

#include <boost/function.hpp>
#include <boost/shared_ptr.hpp>
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>

namespace HAMMER {

/** One resource a pair needs to run, and how much of it (PairOptions::resources). */
struct ResourceClaim {
  /** A claim of one unit of @p resource, e.g. "icub.left_arm", "kinect.upper_body", "cpu". */
  ResourceClaim(const char* resource) : name(resource) {}  // NOLINT: implicit, so {"a", "b"} works
  ResourceClaim(const std::string& resource, double units = 1.0) : name(resource), amount(units) {}  // NOLINT
  std::string name;
  /** Units of the resource the pair uses per step (BudgetAttention adds them up), > 0. */
  double amount = 1.0;
};

/** What the attention policy knows of one pair's request for one resource. */
struct AttentionRequest {
  std::size_t pair = 0;           ///< registration index (Core::pairs() order)
  double confidence = 0.0;        ///< as of the last completed step (setters applied)
  std::uint64_t evaluations = 0;  ///< confidence updates since it was last set or reset
  double lastChange = 0.0;        ///< confidence change of its last evaluation (0 if none since the reset)
  std::uint64_t idleSteps = 0;    ///< steps since the pair last ran (all steps so far if never)
  bool neverRan = true;           ///< the pair has not run since registration
  double amount = 1.0;            ///< ResourceClaim::amount
  double saliency = 0.0;          ///< AttentionPolicy::saliency() of this request
};

/**
 * Decides, every step and for every resource, which requesters get it.
 *
 * Each step the Core computes saliency() for every request, sorts the
 * requests of a resource by decreasing saliency (ties: the pair idle for
 * longer first, then registration order; NaN counts as the lowest
 * saliency), and calls grant() with them. A pair runs in that step only if
 * every resource it claims granted it.
 *
 * Thread safety: the Core calls both functions on the thread that runs the
 * step, one call at a time, before any pair of the step runs; a policy
 * shared between Cores must protect its own state. An exception thrown by
 * either is reported as a ModelError (stage Attention, empty pair name) and
 * that step runs every pair, as without attention.
 */
class AttentionPolicy {
 public:
  typedef boost::shared_ptr<AttentionPolicy> Ptr;
  typedef boost::shared_ptr<const AttentionPolicy> KPtr;

  virtual ~AttentionPolicy();

  /** The saliency of a request. Default: the pair's confidence (the paper's choice). */
  virtual double saliency(const AttentionRequest& request) const;

  /**
   * Marks which of the @p count requests of @p resource are granted:
   * @p granted[i] = true for the chosen ones (all start false).
   * @p requests are sorted as described above.
   */
  virtual void grant(const std::string& resource, const AttentionRequest* requests, std::size_t count,
                     bool* granted) const = 0;
};

/** A saliency: a function of a request's confidence (and its history). */
typedef boost::function<double(const AttentionRequest&)> SaliencyFunction;

/** The pair's confidence: the paper's saliency, and the default. */
double confidenceSaliency(const AttentionRequest& request);

/**
 * The mean confidence change per evaluation, confidence / evaluations
 * (CoreOptions::initialConfidence should be 0). A pair never evaluated
 * since its last reset is maximally salient (+infinity), so that every
 * requester is tried once before the policy settles on the best. Use it
 * when confidence changes are never negative: with plain sums, the pairs
 * attended first would stay ahead merely because they were evaluated more
 * often.
 */
double meanConfidenceSaliency(const AttentionRequest& request);

/**
 * The confidence change of the pair's last evaluation (+infinity if none
 * since its last reset): how well the pair explains the world now, rather
 * than on average since the reset, so that a pair whose behaviour has
 * begun stands out at its next evaluation.
 */
double recentConfidenceSaliency(const AttentionRequest& request);

/**
 * Grants each resource to its k most salient requesters (k per resource;
 * resources not listed get the default k). Of the k places, @p explore go
 * instead to the requesters idle for longest among the others, in turn:
 * what the most salient do not explain is still looked at now and then
 * (exploration), so that a skipped pair whose behaviour begins is noticed.
 * k at least the number of requesters means nobody is skipped, and every
 * result is bit-identical to a Core without attention.
 */
class TopKAttention : public AttentionPolicy {
 public:
  /** @throws UsageError if @p saliency is empty or @p explore > @p k */
  explicit TopKAttention(std::size_t k, const SaliencyFunction& saliency = &confidenceSaliency,
                         std::size_t explore = 0);
  /** Sets k for one resource. @throws UsageError if @p k < the exploration places */
  TopKAttention& set(const std::string& resource, std::size_t k);
  std::size_t k(const std::string& resource) const;

  double saliency(const AttentionRequest& request) const override;
  void grant(const std::string& resource, const AttentionRequest* requests, std::size_t count,
             bool* granted) const override;

 private:
  std::size_t k_;
  SaliencyFunction saliency_;
  std::size_t explore_;
  std::map<std::string, std::size_t> perResource_;
};

/**
 * Grants each resource, in order of saliency, to every requester whose
 * amount still fits in the resource's budget (a CPU budget in ns, a number
 * of sensors, ...): greedy, so a cheaper, less salient request may use what
 * a more expensive one left.
 */
class BudgetAttention : public AttentionPolicy {
 public:
  /** @throws UsageError if @p saliency is empty */
  explicit BudgetAttention(double budget, const SaliencyFunction& saliency = &confidenceSaliency);
  BudgetAttention& set(const std::string& resource, double budget);
  double budget(const std::string& resource) const;

  double saliency(const AttentionRequest& request) const override;
  void grant(const std::string& resource, const AttentionRequest* requests, std::size_t count,
             bool* granted) const override;

 private:
  double budget_;
  SaliencyFunction saliency_;
  std::map<std::string, double> perResource_;
};

}  // namespace HAMMER
