#pragma once
// Named time series (one row per record, a column per quantity) in an HDF5 group, appended row
// by row into extendible datasets and flushed after every row.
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
  /// Appends one row (values in column order) and flushes.
  void append(const std::vector<double>& row);
  void setAttribute(const std::string& name, double value);
  void setAttribute(const std::string& name, const std::string& value);
  /// Writes a whole 1-D dataset of doubles (or int64) under `path` (e.g. "/messages/w000001/x").
  void writeArray(const std::string& path, const std::vector<double>& values);
  void writeArray(const std::string& path, const std::vector<long long>& values);
  std::size_t rows() const { return rows_; }

 private:
  std::string path_;
  std::vector<std::string> columns_;
  long long file_ = -1;
  long long group_ = -1;
  std::vector<long long> datasets_;
  std::size_t rows_ = 0;
};

}  // namespace sphdem::output
