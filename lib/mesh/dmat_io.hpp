#pragma once
// libigl's DMAT matrix files (data/skinning/FORMAT.md): the exchange format for per-vertex data
// (handles, weights, poses) so libigl users can read what deform exports.
#include <Eigen/Core>
#include <string>

namespace deform {

/// Read a DMAT file.
///
/// ASCII: first line `cols rows`, then cols*rows numbers in COLUMN-MAJOR order (all of column 0
/// first), separated by any whitespace. Binary (libigl's writeDMAT(..., ascii=false)): a first line
/// `0 0`, a second line `cols rows`, then cols*rows little-endian float64, column-major.
///
/// @param path  file to read
/// @return      rows by cols matrix
/// @throws InputError naming the file and what is wrong: missing file, bad or negative header,
///         non-numeric token (with its line), NaN or infinite entry (with its row and column),
///         too few numbers, trailing numbers beyond cols*rows.
Eigen::MatrixXd read_dmat(const std::string& path);

/// Write a DMAT file atomically (write_file_atomic). ASCII: header `cols rows`, then one number per
/// line, column-major, each printed with the shortest decimal that reads back to the same double
/// (std::to_chars), so read_dmat(write_dmat(M)) == M bit for bit. Binary (libigl's variant):
/// `0 0\n`, `cols rows\n`, then the column-major little-endian doubles; for the 18k x 28 weights
/// of the human that is 4 MB instead of ~9 MB of text.
///
/// @param path    file to write (folders are created)
/// @param M       rows by cols matrix; must be finite
/// @param binary  write libigl's binary variant instead of text
/// @throws RuntimeFailure if the file cannot be written or M holds NaN/inf (libigl could not read it)
void write_dmat(const std::string& path, const Eigen::MatrixXd& M, bool binary = false);

}  // namespace deform
