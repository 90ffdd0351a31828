#pragma once
// Named time series (one row per record, a column per quantity) in an HDF5 group, appended into
// extendible datasets. Rows are kept in memory and written in blocks: at most kFlushRows rows or
// kFlushSeconds after the first unwritten one, at flush(), and on destruction. (Written row by
// row, each with its HDF5 flush, the coupler's record took 4 % of a coupled run's CPU.)
#include <chrono>
#include <string>
#include <vector>

namespace sphdem::output {

class SeriesWriter {
 public:
  /// Creates (truncates) `h5Path` with group `group` holding one 1-D dataset per column.
  SeriesWriter(std::string h5Path, std::string group, std::vector<std::string> columns);
  /// Restart: reopens the existing `h5Path` written by this class and keeps its first
  /// `keepRows` rows (the rest, written after the checkpoint, are cut off). Throws IoError if the
  /// file, the group or a column is missing, or holds fewer rows.
  struct Resume {
    std::size_t keepRows;
  };
  SeriesWriter(std::string h5Path, std::string group, std::vector<std::string> columns, Resume resume);
  ~SeriesWriter();
  SeriesWriter(const SeriesWriter&) = delete;
  SeriesWriter& operator=(const SeriesWriter&) = delete;
  static constexpr std::size_t kFlushRows = 1000;
  static constexpr double kFlushSeconds = 1.0;
  /// Appends one row (values in column order); written to the file within the limits above.
  void append(const std::vector<double>& row);
  /// Writes the rows kept in memory and flushes the file. Throws IoError if the write fails.
  void flush();
  void setAttribute(const std::string& name, double value);
  void setAttribute(const std::string& name, const std::string& value);
  /// A text attribute on one column's dataset (e.g. "units", "description").
  void setColumnAttribute(const std::string& column, const std::string& name,
                          const std::string& value);
  /// Writes a whole 1-D dataset of doubles (or int64) under `path` (e.g. "/messages/w000001/x").
  void writeArray(const std::string& path, const std::vector<double>& values);
  void writeArray(const std::string& path, const std::vector<long long>& values);
  /// Rows appended so far (written or not).
  std::size_t rows() const { return rows_ + pendingRows_; }

 private:
  std::string path_;
  std::vector<std::string> columns_;
  long long file_ = -1;
  long long group_ = -1;
  std::vector<long long> datasets_;
  std::size_t rows_ = 0;                       // in the file
  std::vector<std::vector<double>> pending_;   // per column, rows not yet written
  std::size_t pendingRows_ = 0;
  std::chrono::steady_clock::time_point firstPending_;
};

}  // namespace sphdem::output
