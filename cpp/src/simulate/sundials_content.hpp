// The content of SUNDIALS's serial vectors and dense matrices under short
// names, for the compiled vector, matrix and LU kernels (sundials_kernels.hpp).
// Dense matrices are column-major, the columns contiguous (ldata = rows x columns).
#pragma once

#include <nvector/nvector_serial.h>
#include <sunmatrix/sunmatrix_dense.h>

namespace swarmc::sundials_content {

inline sunindextype size(N_Vector v) { return NV_LENGTH_S(v); }
inline double* data(N_Vector v) { return NV_DATA_S(v); }

inline double* entries(SUNMatrix A) { return SUNDenseMatrix_Data(A); }
inline sunindextype rows(SUNMatrix A) { return SUNDenseMatrix_Rows(A); }
inline sunindextype columns(SUNMatrix A) { return SUNDenseMatrix_Columns(A); }
inline sunindextype entry_count(SUNMatrix A) { return SUNDenseMatrix_LData(A); }

}  // namespace swarmc::sundials_content
