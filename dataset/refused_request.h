// The one error type for a request refused before anything was written: a
// bad option, a bad scene or recipe, an output folder holding something else.
// The ldy commands exit 2 on it, and 1 on any other error (a failure).
#pragma once

#include <stdexcept>

namespace ldy::dataset {

class RefusedRequest : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace ldy::dataset
