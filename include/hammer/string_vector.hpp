#pragma once

/** @file
 * StringVector: a list of names (subscriptions, dependencies, aspect names).
 */

#include <string>
#include <vector>

namespace HAMMER {

/** A list of names: subscriptions, dependencies, aspect names (the paper's type). */
typedef std::vector<std::string> StringVector;

}  // namespace HAMMER
