#pragma once
// Building blocks of the parameter structs' validate() functions. Each returns an empty string
// when the rule holds, otherwise "name = value is not allowed: rule" (NaN and Inf always fail).

#include <initializer_list>
#include <string>

#include "flatflight/core/types.h"

namespace flatflight {

/// "name = value is not allowed: rule".
std::string rule_broken(const std::string& name, double value, const std::string& rule);

std::string check_positive(const std::string& name, double value);     ///< finite, > 0
std::string check_nonnegative(const std::string& name, double value);  ///< finite, >= 0
/// finite and lo <= value <= hi; `rule` describes the range in the message.
std::string check_range(const std::string& name, double value, double lo, double hi,
                        const std::string& rule);
/// Element-wise check_positive / check_nonnegative, naming "name[i]".
std::string check_positive(const std::string& name, const Vec3& value);
std::string check_nonnegative(const std::string& name, const Vec3& value);

/// The first non-empty message, or empty.
std::string first_error(std::initializer_list<std::string> messages);

}  // namespace flatflight
