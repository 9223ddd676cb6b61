#include <hammer/attention.hpp>

#include <limits>

#include <hammer/errors.hpp>

namespace HAMMER {

AttentionPolicy::~AttentionPolicy() = default;

double AttentionPolicy::saliency(const AttentionRequest& request) const { return request.confidence; }

double confidenceSaliency(const AttentionRequest& request) { return request.confidence; }

double meanConfidenceSaliency(const AttentionRequest& request) {
  if (request.evaluations == 0) return std::numeric_limits<double>::infinity();
  return request.confidence / static_cast<double>(request.evaluations);
}

double recentConfidenceSaliency(const AttentionRequest& request) {
  if (request.evaluations == 0) return std::numeric_limits<double>::infinity();
  return request.lastChange;
}

// ---------------------------------------------------------------- top-k

TopKAttention::TopKAttention(std::size_t k, const SaliencyFunction& saliency, std::size_t explore)
    : k_(k), saliency_(saliency), explore_(explore) {
  if (!saliency_) throw UsageError("TopKAttention: the saliency function is empty");
  if (explore_ > k_) throw UsageError("TopKAttention: more exploration places than k");
}

TopKAttention& TopKAttention::set(const std::string& resource, std::size_t k) {
  if (explore_ > k)
    throw UsageError("TopKAttention: k of '" + resource + "' is below the exploration places");
  perResource_[resource] = k;
  return *this;
}

std::size_t TopKAttention::k(const std::string& resource) const {
  if (perResource_.empty()) return k_;
  const auto it = perResource_.find(resource);
  return it == perResource_.end() ? k_ : it->second;
}

double TopKAttention::saliency(const AttentionRequest& request) const { return saliency_(request); }

void TopKAttention::grant(const std::string& resource, const AttentionRequest* requests, std::size_t count,
                          bool* granted) const {
  const std::size_t k = this->k(resource);
  // requests are sorted by saliency: the first k - explore are the most salient.
  for (std::size_t i = 0; i < count && i < k - explore_; ++i) granted[i] = true;
  for (std::size_t e = 0; e < explore_; ++e) {
    std::size_t chosen = count;
    for (std::size_t i = 0; i < count; ++i) {
      if (granted[i]) continue;
      // Longest idle first; among equals, the more salient (the earlier).
      if (chosen == count || requests[i].idleSteps > requests[chosen].idleSteps) chosen = i;
    }
    if (chosen == count) return;
    granted[chosen] = true;
  }
}

// --------------------------------------------------------------- budget

BudgetAttention::BudgetAttention(double budget, const SaliencyFunction& saliency)
    : budget_(budget), saliency_(saliency) {
  if (!saliency_) throw UsageError("BudgetAttention: the saliency function is empty");
}

BudgetAttention& BudgetAttention::set(const std::string& resource, double budget) {
  perResource_[resource] = budget;
  return *this;
}

double BudgetAttention::budget(const std::string& resource) const {
  if (perResource_.empty()) return budget_;
  const auto it = perResource_.find(resource);
  return it == perResource_.end() ? budget_ : it->second;
}

double BudgetAttention::saliency(const AttentionRequest& request) const { return saliency_(request); }

void BudgetAttention::grant(const std::string& resource, const AttentionRequest* requests, std::size_t count,
                            bool* granted) const {
  double left = budget(resource);
  for (std::size_t i = 0; i < count; ++i) {
    if (requests[i].amount <= left) {
      granted[i] = true;
      left -= requests[i].amount;
    }
  }
}

}  // namespace HAMMER
