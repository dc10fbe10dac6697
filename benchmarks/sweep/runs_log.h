#pragma once

// A sweep's durable out_dir/runs.jsonl: one record line per finished run, appended whole and
// fsync'ed (a crash or kill loses at most the runs in progress), and what --resume reads back:
// the keys already recorded, after cutting off a torn last line.

#include <mutex>
#include <ostream>
#include <set>
#include <string>
#include <vector>

namespace warmstart::sweep {

// Appends whole lines to a file, each followed by fsync. A kill can still end a large write()
// between page copies: the file may then end in one torn line (no newline), which the next
// --resume cuts off before it appends (RecordedKeys) and readers ignore with a notice.
class DurableAppender {
 public:
  explicit DurableAppender(const std::string& path);
  ~DurableAppender();
  // Throws InputError when the line cannot be written whole (a full disk, an I/O error); the
  // file is then cut back to its previous whole records.
  void Append(const std::string& line);

 private:
  std::string path_;
  int fd_ = -1;
  std::mutex mutex_;
  bool tore_once_ = false;
};

// The keys recorded in a runs.jsonl; a torn last line (a killed writer: text after the last
// newline) is cut off the file, so that appends start clean, and *cut_torn_line says so. A malformed complete line is an InputError naming file and line, and so is, when
// `expected_config_hash` is given, a record made with another config hash (another config, or
// an older world generator): resuming would silently mix two experiments.
std::vector<std::string> RecordedKeys(const std::string& runs_path,
                                      const std::string* expected_config_hash = nullptr,
                                      bool* cut_torn_line = nullptr);

// The keys of the runs already recorded in `runs_path` (none without `resume`, where the file
// must be empty or missing); a torn final line cut off is reported on `progress`.
std::set<std::string> KeysAlreadyRecorded(bool resume, const std::string& runs_path,
                                          const std::string& config_hash, std::ostream& progress);

}  // namespace warmstart::sweep
