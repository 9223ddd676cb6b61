#include <hammer/attention.hpp>

#include <limits>

namespace HAMMER {

AttentionPolicy::~AttentionPolicy() = default;

double AttentionPolicy::saliency(const AttentionRequest& request) const { return request.confidence; }

double meanConfidenceSaliency(const AttentionRequest& request) {
  if (request.evaluations == 0) return std::numeric_limits<double>::infinity();
  return request.confidence / static_cast<double>(request.evaluations);
}

// ---------------------------------------------------------------- top-k

TopKAttention::TopKAttention(std::size_t k, bool mean) : k_(k), mean_(mean) {}

TopKAttention& TopKAttention::set(const std::string& resource, std::size_t k) {
  perResource_[resource] = k;
  return *this;
}

std::size_t TopKAttention::k(const std::string& resource) const {
  if (perResource_.empty()) return k_;
  const auto it = perResource_.find(resource);
  return it == perResource_.end() ? k_ : it->second;
}

double TopKAttention::saliency(const AttentionRequest& request) const {
  return mean_ ? meanConfidenceSaliency(request) : request.confidence;
}

void TopKAttention::grant(const std::string& resource, const AttentionRequest* /*requests*/,
                          std::size_t count, bool* granted) const {
  const std::size_t n = k(resource);
  for (std::size_t i = 0; i < count && i < n; ++i) granted[i] = true;
}

// --------------------------------------------------------------- budget

BudgetAttention::BudgetAttention(double budget, bool mean) : budget_(budget), mean_(mean) {}

BudgetAttention& BudgetAttention::set(const std::string& resource, double budget) {
  perResource_[resource] = budget;
  return *this;
}

double BudgetAttention::budget(const std::string& resource) const {
  if (perResource_.empty()) return budget_;
  const auto it = perResource_.find(resource);
  return it == perResource_.end() ? budget_ : it->second;
}

double BudgetAttention::saliency(const AttentionRequest& request) const {
  return mean_ ? meanConfidenceSaliency(request) : request.confidence;
}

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
