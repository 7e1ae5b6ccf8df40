#pragma once
// The uploads a store knows, by content id, shared between request threads.
#include <exception>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <utility>

#include "upload_folder.hpp"

namespace pem::server {

template <class Record>
class RecordIndex {
 public:
  std::shared_ptr<const Record> find(const std::string& id) const {
    std::lock_guard lock(mutex_);
    const auto it = records_.find(id);
    return it == records_.end() ? nullptr : it->second;
  }
  size_t size() const {
    std::lock_guard lock(mutex_);
    return records_.size();
  }
  // The first record stored under an id stays: returns it, and whether it is this one.
  std::pair<std::shared_ptr<const Record>, bool> insert(const std::string& id, std::shared_ptr<const Record> record) {
    std::lock_guard lock(mutex_);
    const auto [it, inserted] = records_.emplace(id, std::move(record));
    return {it->second, inserted};
  }
  // The records a previous run left in `folder` (upload_folder.hpp) whose file is still there;
  // one missing a field is skipped like one that does not parse.
  template <class FromJson>
  void load(const std::filesystem::path& folder, const FromJson& from_json) {
    for (const auto& [id, json] : read_records(folder)) {
      try {
        std::shared_ptr<const Record> record = from_json(json);
        if (std::filesystem::is_regular_file(record->file)) insert(id, std::move(record));
      } catch (const std::exception&) {
      }
    }
  }
  // The record removed, or null when there was none.
  std::shared_ptr<const Record> erase(const std::string& id) {
    std::lock_guard lock(mutex_);
    const auto it = records_.find(id);
    if (it == records_.end()) return nullptr;
    auto record = std::move(it->second);
    records_.erase(it);
    return record;
  }

 private:
  mutable std::mutex mutex_;
  std::map<std::string, std::shared_ptr<const Record>> records_;
};

}  // namespace pem::server
