#pragma once
// One subset: zero-normalised cross-correlation integer search and inverse-compositional
// Gauss-Newton (IC-GN, Baker-Matthews; Pan 2013) with the first-order shape function on the
// bicubic B-spline interpolant of the deformed image. The ZNSSD criterion makes it insensitive to
// offset and scale changes of grey level. The reference Hessian is built once per subset.
#include "dic/bspline_image.hpp"
#include "dic/settings.hpp"
#include "dic/warp.hpp"
#include "image/image.hpp"

#include <vector>

namespace mush::analysis {

struct SubsetResult {
    Warp warp;
    double zncc = -1;    // zero-normalised cross-correlation at the solution (1 = perfect)
    int iterations = 0;
    bool converged = false;
};

// d/dx and d/dy of the image's cubic B-spline at every pixel.
void reference_gradients(const BSplineImage& spline, Image& gx, Image& gy);

class SubsetCorrelator {
  public:
    // The images must outlive the correlator. ref_gx, ref_gy: gradient of the reference's
    // B-spline at the pixels (reference_gradients()), computed once per image because subsets
    // overlap many times over.
    SubsetCorrelator(const Image& ref, const Image& ref_gx, const Image& ref_gy, const Image& def,
                     const BSplineImage& def_spline, const DicSettings& s);

    // Refines `guess` at the reference point (x0, y0) (integer pixel). Not thread-safe: use one
    // correlator per thread (it owns the subset buffers).
    SubsetResult refine(int x0, int y0, const Warp& guess);
    // Best integer displacement by ZNCC within +-radius of (gu, gv); returns zncc there.
    double integer_search(int x0, int y0, double gu, double gv, int radius, int& du, int& dv);
    // Integer search and refinement.
    SubsetResult search_and_refine(int x0, int y0, double gu, double gv, int radius);

  private:
    bool prepare_reference(int x0, int y0);
    const Image& ref_;
    const Image& gx_;
    const Image& gy_;
    const Image& def_;
    const BSplineImage& defs_;
    DicSettings s_;
    int half_;
    int px0_ = -1, py0_ = -1;  // reference subset currently prepared
    bool ref_ok_ = false;
    std::vector<float> f_;     // zero-mean reference grey values
    std::vector<float> J_;     // 6 steepest-descent images per pixel
    std::vector<float> line_, scratch_; // one warped subset row and its interpolation weights
    double fnorm_ = 0;
    double sumJ_[6] = {}, sumJf_[6] = {};
    double Hinv_[36] = {};
};

} // namespace mush::analysis
