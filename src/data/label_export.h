#pragma once
// Exports what the label store holds: CSV (every label, one row each) and the HDF5 label file
// of docs/data-formats.md (no ground_truth group). Both write to "<path>.tmp" and rename, so a
// failed export never leaves a half-written file under the requested name.
#include <cstdint>
#include <string>

#include "data/label_io.h"
#include "data/label_store.h"

namespace prec::data {

struct ExportSummary {
  std::uint64_t written = 0;         // labels in the output file
  std::uint64_t skipped_inline = 0;  // HDF5 only: inline-segment labels have no pool row
};

// Columns: label_id,user_id,segment_id,value,stamp,has_segment (strings quoted, RFC 4180).
ExportSummary exportCsv(const LabelStore& store, const std::string& path);

// The label file refers to pool rows, so labels with an inline segment are left out (and
// counted in skipped_inline). users/ids is sorted by user id.
ExportSummary exportHdf5(const LabelStore& store, const std::string& path);
// The LabelSet exportHdf5 writes, built from the store (exposed for tests).
LabelSet labelSetFromStore(const LabelStore& store, std::uint64_t* skipped_inline = nullptr);

// "csv" or "hdf5"; throws prec::Error naming the format otherwise.
ExportSummary exportLabels(const LabelStore& store, const std::string& format,
                           const std::string& path);

}  // namespace prec::data
