#pragma once
// VTK units only: the one way polydem writes a vtkPolyData (XML, appended raw
// data) through an AtomicFile.
#include <vtkErrorCode.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataWriter.h>
#include <vtkNew.h>

#include <stdexcept>
#include <string>

#include "polydem/io/atomic_file.hpp"

namespace polydem::detail {

/// Writes `data` to `file`'s temporary path and commits it; throws
/// std::runtime_error naming `path` when VTK fails.
inline void write_polydata(vtkPolyData* data, AtomicFile& file, const std::string& path) {
  vtkNew<vtkXMLPolyDataWriter> writer;
  writer->SetFileName(file.temp_path().string().c_str());
  writer->SetInputData(data);
  writer->SetDataModeToAppended();
  writer->EncodeAppendedDataOff();
  if (writer->Write() != 1) {
    // vtkErrorCode's names live in a library polydem does not link.
    const unsigned long code = writer->GetErrorCode();
    const std::string why = code == vtkErrorCode::OutOfDiskSpaceError  ? "a write failed (disk full or file too large)"
                            : code == vtkErrorCode::CannotOpenFileError ? "cannot open the file"
                                                                        : "VTK error code " + std::to_string(code);
    throw std::runtime_error("cannot write '" + path + "' (VTK): " + why);
  }
  file.commit();
}

}  // namespace polydem::detail
