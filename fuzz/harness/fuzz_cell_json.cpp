// fuzz_cell_json.cpp - hostsim's cell file reader (hostsim/cell.cpp: parse_cell_json, the text
// path of load_cell_json) on arbitrary bytes.
//
// Invariants: no crash, no exception; refused -> an error naming the file; accepted -> every
// number finite, the table size positive, the mannequin radii within the firmware's
// conservative ones (check_radii), T_W_B a rigid transform (R orthonormal, det +1).
#include <cmath>
#include <string>

#include "fuzz_check.h"
#include "hostsim/cell.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size > 65536u) {
        return 0;
    }
    const std::string text(reinterpret_cast<const char *>(data), size);
    hostsim::CellConfig c;
    std::string err;
    const bool ok = hostsim::parse_cell_json(text, "fuzz.json", &c, &err);
    if (!ok) {
        FUZZ_REQUIRE(err.rfind("fuzz.json", 0) == 0, "error does not name the file: %.80s", err.c_str());
        return 0;
    }
    FUZZ_REQUIRE(c.T_W_B.matrix().allFinite(), "T_W_B not finite");
    const Eigen::Matrix3d R = c.T_W_B.linear();
    FUZZ_REQUIRE((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-9, "R not orthonormal");
    FUZZ_REQUIRE(std::fabs(R.determinant() - 1.0) < 1e-9, "det R = %g", R.determinant());
    FUZZ_REQUIRE(c.table_center_W.allFinite() && c.table_size.allFinite() && c.gravity_W.allFinite(), "not finite");
    FUZZ_REQUIRE(c.table_size.minCoeff() > 0.0, "table size %g", c.table_size.minCoeff());
    std::string why;
    FUZZ_REQUIRE(hostsim::check_radii(c.radii, &why), "radii: %s", why.c_str());
    return 0;
}
