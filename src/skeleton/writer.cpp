#include <hammer/skeleton/writer.hpp>

#include <hammer/skeleton/readers.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <ostream>

namespace HAMMER {
namespace skeleton {

namespace {

bool hasControl(const std::string& s) {
  return std::any_of(s.begin(), s.end(), [](char c) {
    const unsigned char u = static_cast<unsigned char>(c);
    return u < 0x20 || u == 0x7f;
  });
}

// True if the reader would take @p name for the time or a joint column.
bool isReservedColumn(const std::string& name) {
  if (name == "time" || name == "body") return true;
  const std::size_t n = name.size();
  Joint joint;
  return n > 2 && name[n - 2] == '_' && (name[n - 1] == 'x' || name[n - 1] == 'y' || name[n - 1] == 'z') &&
         jointFromName(name.data(), n - 2, joint);
}

void appendFixed(std::string& out, double value) {
  char buffer[64];
  const std::to_chars_result r =
      std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::fixed, 6);
  out.append(buffer, r.ptr);
}

}  // namespace

CsvSkeletonWriter::CsvSkeletonWriter(std::ostream& out, const std::vector<Joint>& joints,
                                     const std::vector<std::string>& extraColumns,
                                     const std::vector<std::string>& comments, bool bodyColumn)
    : out_(&out), joints_(joints), extraColumns_(extraColumns), bodyColumn_(bodyColumn) {
  writeHeader(comments);
}

CsvSkeletonWriter::CsvSkeletonWriter(const std::string& path, const std::vector<Joint>& joints,
                                     const std::vector<std::string>& extraColumns,
                                     const std::vector<std::string>& comments, bool bodyColumn)
    : file_(new std::ofstream(path, std::ios::out | std::ios::binary | std::ios::trunc)),
      out_(file_.get()),
      joints_(joints),
      extraColumns_(extraColumns),
      bodyColumn_(bodyColumn) {
  if (!file_->is_open()) throw Error("CsvSkeletonWriter: cannot open '" + path + "' for writing");
  writeHeader(comments);
}

CsvSkeletonWriter::~CsvSkeletonWriter() = default;

void CsvSkeletonWriter::writeHeader(const std::vector<std::string>& comments) {
  if (joints_.empty()) throw UsageError("CsvSkeletonWriter: no joints to write");
  bool seen[kJointCount] = {};
  for (const Joint j : joints_) {
    const std::size_t i = jointIndex(j);
    if (i >= kJointCount) throw UsageError("CsvSkeletonWriter: invalid joint value");
    if (seen[i]) throw UsageError(std::string("CsvSkeletonWriter: duplicate joint ") + jointName(j));
    seen[i] = true;
  }
  for (std::size_t k = 0; k < extraColumns_.size(); ++k) {
    const std::string& c = extraColumns_[k];
    if (c.empty() || c.find(',') != std::string::npos || hasControl(c) || c[0] == '#') {
      throw UsageError("CsvSkeletonWriter: bad extra column name '" + c + "'");
    }
    if (isReservedColumn(c)) {
      throw UsageError("CsvSkeletonWriter: extra column '" + c +
                       "' clashes with the time, body or a joint column");
    }
    if (std::find(extraColumns_.begin(), extraColumns_.begin() + static_cast<std::ptrdiff_t>(k), c) !=
        extraColumns_.begin() + static_cast<std::ptrdiff_t>(k)) {
      throw UsageError("CsvSkeletonWriter: duplicate extra column '" + c + "'");
    }
  }
  std::string header;
  for (const std::string& c : comments) {
    if (hasControl(c))
      throw UsageError("CsvSkeletonWriter: comment contains a control character or line break");
    header += "# ";
    header += c;
    header += '\n';
  }
  header += "time";
  if (bodyColumn_) header += ",body";
  for (const Joint j : joints_) {
    for (const char* axis : {"_x", "_y", "_z"}) {
      header += ',';
      header += jointName(j);
      header += axis;
    }
  }
  for (const std::string& c : extraColumns_) {
    header += ',';
    header += c;
  }
  header += '\n';
  out_->write(header.data(), static_cast<std::streamsize>(header.size()));
  if (!*out_) throw Error("CsvSkeletonWriter: write failed");
}

void CsvSkeletonWriter::write(const Skeleton& frame, const std::vector<std::string>& extraValues) {
  if (extraValues.size() != extraColumns_.size()) {
    throw UsageError("CsvSkeletonWriter: " + std::to_string(extraValues.size()) + " extra values for " +
                     std::to_string(extraColumns_.size()) + " extra columns");
  }
  if (!std::isfinite(frame.time)) throw UsageError("CsvSkeletonWriter: time is not finite");
  row_.clear();
  appendFixed(row_, frame.time);
  // Compare the printed times, as the reader will.
  double printed = 0;
  std::from_chars(row_.data(), row_.data() + row_.size(), printed);
  // With a body column, rows of several bodies interleave; each body's order is the consumer's.
  if (!bodyColumn_ && rows_ > 0 && printed < lastTime_) {
    throw UsageError("CsvSkeletonWriter: time goes backwards (" + row_ + " s)");
  }
  if (bodyColumn_) {
    char buffer[24];
    const std::to_chars_result r = std::to_chars(buffer, buffer + sizeof buffer, frame.body);
    row_ += ',';
    row_.append(buffer, r.ptr);
  }
  for (const Joint j : joints_) {
    const JointSample& s = frame[j];
    if (!s.tracked) {
      row_ += ",,,";
      continue;
    }
    for (const double v : {s.position.x, s.position.y, s.position.z}) {
      if (!std::isfinite(v) || std::fabs(v) > kMaxCoordinate) {
        throw UsageError(std::string("CsvSkeletonWriter: position of ") + jointName(j) +
                         " is not finite or exceeds 1e6 m");
      }
      row_ += ',';
      appendFixed(row_, v);
    }
  }
  for (const std::string& v : extraValues) {
    if (v.find(',') != std::string::npos || hasControl(v)) {
      throw UsageError("CsvSkeletonWriter: extra value contains ',' or a control character");
    }
    row_ += ',';
    row_ += v;
  }
  row_ += '\n';
  lastTime_ = printed;
  out_->write(row_.data(), static_cast<std::streamsize>(row_.size()));
  if (!*out_) throw Error("CsvSkeletonWriter: write failed");
  ++rows_;
}

void CsvSkeletonWriter::flush() {
  out_->flush();
  if (!*out_) throw Error("CsvSkeletonWriter: flush failed");
}

}  // namespace skeleton
}  // namespace HAMMER
