#pragma once

/** @file
 * Confidences and the confidence function.
 */

#include <boost/function.hpp>
#include <map>
#include <string>

#include <hammer/state.hpp>

namespace HAMMER {

/** Pair name -> confidence. */
typedef std::map<std::string, double> ConfidenceMap;

/**
 * Change in a pair's confidence after one step.
 *
 * Called as f(pair, actual, predicted) where @p actual holds the pair's
 * subscribed aspects as they arrived at step t and @p predicted the same
 * aspects as the pair predicted them at step t-1. The return value is added
 * to the pair's confidence (after multiplying it by PairOptions::decay, 1 by
 * default). A NaN or infinite return, or a finite one that
 * would overflow a finite confidence to an infinity, leaves the confidence
 * unchanged and is reported as a NonFiniteConfidenceError.
 *
 * The function is called from worker threads, concurrently for different
 * pairs: it must not modify shared data without protecting it.
 */
typedef boost::function<double(const std::string& pair, const State& actual, const State& predicted)>
    ConfidenceFunction;

}  // namespace HAMMER
