#include "gpu/validation_scope.hpp"

namespace pem::gpu {
namespace {

thread_local ValidationScope* innermost = nullptr;

}  // namespace

ValidationScope::ValidationScope() : outer_(innermost) { innermost = this; }

ValidationScope::~ValidationScope() {
  innermost = outer_;
  if (!outer_) return;
  for (ValidationMessage& m : messages_) outer_->messages_.push_back(std::move(m));
}

bool ValidationScope::deliver(ValidationMessage& message) {
  if (!innermost) return false;
  innermost->messages_.push_back(std::move(message));
  return true;
}

}  // namespace pem::gpu
