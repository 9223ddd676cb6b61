#pragma once

/** @file
 * Writer of the project's own skeleton CSV format (docs/recording_format.md).
 */

#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

#include <hammer/errors.hpp>
#include <hammer/skeleton/skeleton.hpp>

namespace HAMMER {
namespace skeleton {

/**
 * Writes skeleton frames as CSV that CsvSkeletonReader reads back.
 *
 * Layout: one `# <comment>` line per comment, then the header
 * `time[,body],<joint>_x,<joint>_y,<joint>_z,...[,<extra>...]`, then one row
 * per frame. Time is written in seconds with 6 decimals (µs), positions in
 * metres with 6 decimals (µm); an untracked joint is three empty cells.
 * Numbers are formatted with std::to_chars, independent of the locale.
 * The header is written by the constructor, so a writer that never writes a
 * frame still leaves a valid (empty) recording.
 *
 * Thread safety: one thread at a time per writer.
 */
class CsvSkeletonWriter {
 public:
  /**
   * Writes to @p out, which must outlive the writer.
   * @param joints columns to write, in this order (no duplicates, at least one)
   * @param extraColumns names of extra text columns appended after the joints
   * @param comments lines written before the header, each prefixed with "# "
   * @param bodyColumn write Skeleton::body in a `body` column after `time`;
   *   rows of different bodies may then come in any time order
   * @throws UsageError for a duplicate joint, an empty joint list, an extra
   *   column named like a reserved column or containing `,`, a control
   *   character or a leading `#`, or a comment containing a line break
   */
  CsvSkeletonWriter(std::ostream& out, const std::vector<Joint>& joints,
                    const std::vector<std::string>& extraColumns = {},
                    const std::vector<std::string>& comments = {}, bool bodyColumn = false);

  /**
   * Writes to the file @p path (created or truncated).
   * @throws Error if the file cannot be opened; UsageError as above
   */
  CsvSkeletonWriter(const std::string& path, const std::vector<Joint>& joints,
                    const std::vector<std::string>& extraColumns = {},
                    const std::vector<std::string>& comments = {}, bool bodyColumn = false);

  ~CsvSkeletonWriter();
  CsvSkeletonWriter(const CsvSkeletonWriter&) = delete;
  CsvSkeletonWriter& operator=(const CsvSkeletonWriter&) = delete;

  /**
   * Writes one row. Joints untracked in @p frame become empty cells.
   * @param extraValues one value per extra column (no `,`, no control characters)
   * @throws UsageError if extraValues has the wrong size or a bad value, if
   *   the time or a tracked position is not finite or |position| > 1e6 m, or
   *   if the time (as printed) is earlier than the previous row's
   * @throws Error if the stream fails
   */
  void write(const Skeleton& frame, const std::vector<std::string>& extraValues = {});

  /** Flushes the stream. @throws Error if the stream fails */
  void flush();

  /** Number of rows written. */
  std::size_t rows() const { return rows_; }

 private:
  void writeHeader(const std::vector<std::string>& comments);

  std::unique_ptr<std::ofstream> file_;
  std::ostream* out_;
  std::vector<Joint> joints_;
  std::vector<std::string> extraColumns_;
  std::string row_;
  bool bodyColumn_ = false;
  std::size_t rows_ = 0;
  double lastTime_ = 0;  // as printed in the previous row
};

}  // namespace skeleton
}  // namespace HAMMER
