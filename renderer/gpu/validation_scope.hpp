#pragma once
// Validation messages belong to the work that caused them. The layer calls the messenger
// on the thread making the Vulkan call, so a scope open on that thread collects what
// that thread's calls raise, however many requests share the context.
#include <string>
#include <utility>
#include <vector>

namespace pem::gpu {

struct ValidationMessage {
  std::string severity;  // "error" or "warning"
  std::string text;
};

// Opens on construction, closes on destruction; scopes nest on a thread and a message
// goes to the innermost one. When a scope closes, its messages also pass to the
// enclosing scope, so a caller wrapping a request (a test) sees them too. Messages
// raised outside every scope go to the context's unattributed list.
class ValidationScope {
 public:
  ValidationScope();
  ~ValidationScope();
  ValidationScope(const ValidationScope&) = delete;
  ValidationScope& operator=(const ValidationScope&) = delete;

  const std::vector<ValidationMessage>& messages() const { return messages_; }
  // Removes the messages, so they no longer pass to the enclosing scope (a test that
  // provokes one on purpose).
  std::vector<ValidationMessage> take() { return std::exchange(messages_, {}); }

  // The messenger's entry: true where a scope on this thread took the message.
  static bool deliver(ValidationMessage& message);

 private:
  ValidationScope* outer_;
  std::vector<ValidationMessage> messages_;
};

}  // namespace pem::gpu
