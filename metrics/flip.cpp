#include "metrics/flip.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <deque>
#include <memory>
#include <mutex>

#include "core/error.h"
#include "core/math.h"
#include "metrics/color_space.h"
#include "metrics/mask.h"
#include "metrics/separable_filter.h"

namespace fxt::metrics {

namespace {

// ---- Constants of the paper (Andersson et al. 2020) -------------------------------------------

// Contrast sensitivity of each opponent channel as a sum of Gaussians in frequency,
// S(f) = a1 exp(-b1 f^2) + a2 exp(-b2 f^2) (f in cycles per degree), whose spatial kernels are
// a sqrt(pi / b) exp(-pi^2 x^2 / b), x in degrees.
struct CsfGaussians {
  double a1, b1, a2, b2;
};
constexpr CsfGaussians kCsfAchromatic{1.0, 0.0047, 0.0, 1e-5};
constexpr CsfGaussians kCsfRedGreen{1.0, 0.0053, 0.0, 1e-5};
constexpr CsfGaussians kCsfBlueYellow{34.1, 0.04, 13.5, 0.025};
constexpr double kCsfLargestB = 0.04;  // sets the filters' common radius

// Colour difference: HyAB ^ q_c, then errors below p_c * c_max are spread over [0, p_t) and
// the rest compressed into [p_t, 1].
constexpr double kQc = 0.7;
constexpr double kPc = 0.4;
constexpr double kPt = 0.95;

// Feature difference: detectors of width w (degrees), the difference raised to q_f.
constexpr double kFeatureWidthDegrees = 0.082;  // w
constexpr double kQf = 0.5;

// Hunt effect: chroma appears weaker in the dark, a* and b* scale with 0.01 L*.
constexpr double kHuntScale = 0.01;

constexpr double kMaxPixelsPerDegree = 1000.0;

// Runs f(i) for every pixel index in parallel; each pixel is independent, so the result does
// not depend on the thread count.
template <typename F>
void forEachPixel(std::size_t n, F&& f) {
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t i = r.begin(); i != r.end(); ++i) f(i);
                    });
}

// ---- Stage 1: input to the opponent space ----------------------------------------------------

struct OpponentImage {
  std::array<std::vector<float>, 3> ycxcz;  // Yy, Cx, Cz
  std::vector<float> achromatic;            // Y / Y_white in [0, 1]: the features' input
};

OpponentImage toOpponent(const ChannelSet& set, ColorEncoding encoding) {
  const std::size_t n = set.pixelCount();
  OpponentImage out;
  for (auto& p : out.ycxcz) p.resize(n);
  out.achromatic.resize(n);
  const bool grey = set.channelCount() == 1;
  forEachPixel(n, [&](std::size_t i) {
    dvec3 rgb;
    for (int c = 0; c < 3; ++c) {
      const double v =
          std::clamp(static_cast<double>(set.planes[grey ? 0 : std::size_t(c)][i]), 0.0, 1.0);
      rgb[c] = encoding == ColorEncoding::kSrgb ? srgbToLinearValue(v) : v;
    }
    const dvec3 o = xyzToYcxcz(linearSrgbToXyz(rgb));
    for (int c = 0; c < 3; ++c) out.ycxcz[std::size_t(c)][i] = static_cast<float>(o[c]);
    out.achromatic[i] = static_cast<float>((o.x + 16.0) / 116.0);
  });
  return out;
}

// ---- Stage 2: colour pipeline ----------------------------------------------------------------

// A 2D CSF kernel as a weighted sum of separable Gaussians, normalized to unit sum (a uniform
// image passes unchanged).
struct CsfFilter {
  std::vector<std::vector<double>> taps;  // e_k(i) = exp(-pi^2 (i / ppd)^2 / b_k)
  std::vector<double> weights;            // a_k sqrt(pi / b_k) / (2D sum)
};

CsfFilter csfFilter(const CsfGaussians& csf, double ppd, int radius) {
  CsfFilter f;
  double total = 0.0;
  const std::array<std::array<double, 2>, 2> terms{{{csf.a1, csf.b1}, {csf.a2, csf.b2}}};
  for (const auto& [a, b] : terms) {
    if (a == 0.0) continue;
    std::vector<double> e;
    double sum = 0.0;
    for (int i = -radius; i <= radius; ++i) {
      const double x = i / ppd;  // degrees
      e.push_back(std::exp(-kPi * kPi * x * x / b));
      sum += e.back();
    }
    const double amplitude = a * std::sqrt(kPi / b);
    total += amplitude * sum * sum;  // the 2D kernel e(x) e(y) sums to sum^2
    f.taps.push_back(std::move(e));
    f.weights.push_back(amplitude);
  }
  for (double& w : f.weights) w /= total;
  return f;
}

std::vector<float> applyCsf(const std::vector<float>& plane, int w, int h, const CsfFilter& f) {
  std::vector<float> out(plane.size(), 0.0f);
  for (std::size_t k = 0; k < f.taps.size(); ++k) {
    const auto part = convolveSeparable(plane, w, h, f.taps[k], f.taps[k], Border::kClampToEdge);
    for (std::size_t i = 0; i < out.size(); ++i) {
      out[i] += static_cast<float>(f.weights[k] * part[i]);
    }
  }
  return out;
}

// The filtered opponent colour back in CIELAB, kept inside the display's gamut (linear RGB
// clamped to [0, 1]), with the Hunt adjustment applied.
dvec3 huntAdjustedLab(const dvec3& filteredYcxcz) {
  const dvec3 rgb = glm::clamp(xyzToLinearSrgb(ycxczToXyz(filteredYcxcz)), dvec3(0.0), dvec3(1.0));
  const dvec3 lab = xyzToCielab(linearSrgbToXyz(rgb));
  return {lab.x, kHuntScale * lab.x * lab.y, kHuntScale * lab.x * lab.z};
}

// HyAB (Abasi et al. 2020): city-block in lightness, Euclidean in chroma.
double hyab(const dvec3& a, const dvec3& b) {
  return std::abs(a.x - b.x) + std::hypot(a.y - b.y, a.z - b.z);
}

// c_max: the distance between the two most different colours of the gamut, green and blue.
double colorMax() {
  return std::pow(hyab(huntAdjustedLab(xyzToYcxcz(linearSrgbToXyz({0.0, 1.0, 0.0}))),
                       huntAdjustedLab(xyzToYcxcz(linearSrgbToXyz({0.0, 0.0, 1.0})))),
                  kQc);
}

double remapColorDifference(double distance, double cmax) {
  const double e = std::pow(distance, kQc);
  const double knee = kPc * cmax;
  if (e < knee) return kPt / knee * e;
  return kPt + (e - knee) / (cmax - knee) * (1.0 - kPt);
}

std::array<CsfFilter, 3> csfFilters(double ppd) {
  const int radius =
      static_cast<int>(std::ceil(3.0 * std::sqrt(kCsfLargestB / (2.0 * kPi * kPi)) * ppd));
  return {csfFilter(kCsfAchromatic, ppd, radius), csfFilter(kCsfRedGreen, ppd, radius),
          csfFilter(kCsfBlueYellow, ppd, radius)};
}

// Stage 2 up to the distance: each pixel's filtered colour as Hunt-adjusted CIELAB.
std::vector<dvec3> filteredLab(const OpponentImage& image, int w, int h, const std::array<CsfFilter, 3>& filters) {
  std::array<std::vector<float>, 3> f;
  for (std::size_t c = 0; c < 3; ++c) f[c] = applyCsf(image.ycxcz[c], w, h, filters[c]);
  std::vector<dvec3> lab(f[0].size());
  forEachPixel(lab.size(), [&](std::size_t i) { lab[i] = huntAdjustedLab({f[0][i], f[1][i], f[2][i]}); });
  return lab;
}

std::vector<float> colorDifference(const std::vector<dvec3>& ref, const std::vector<dvec3>& test) {
  const double cmax = colorMax();
  std::vector<float> out(ref.size());
  forEachPixel(out.size(), [&](std::size_t i) {
    out[i] = static_cast<float>(remapColorDifference(hyab(ref[i], test[i]), cmax));
  });
  return out;
}

// ---- Stage 3: feature pipeline ---------------------------------------------------------------

// Gaussian derivative kernels of standard deviation sigma = w ppd / 2 pixels, radius 3 sigma.
// The smoothing Gaussian sums to 1; the derivatives are normalized so that their positive
// taps sum to 1 and their negative taps to -1, so a unit step or spike reads 1 at most.
struct FeatureKernels {
  std::vector<double> gaussian, edge, point;
};

FeatureKernels featureKernels(double ppd) {
  const double sigma = 0.5 * kFeatureWidthDegrees * ppd;
  const int radius = static_cast<int>(std::ceil(3.0 * sigma));
  FeatureKernels k;
  for (int i = -radius; i <= radius; ++i) {
    const double x = i, g = std::exp(-x * x / (2.0 * sigma * sigma));
    k.gaussian.push_back(g);
    k.edge.push_back(-x / (sigma * sigma) * g);
    k.point.push_back((x * x / (sigma * sigma) - 1.0) / (sigma * sigma) * g);
  }
  auto normalizeSum = [](std::vector<double>& v) {
    double s = 0.0;
    for (double x : v) s += x;
    for (double& x : v) x /= s;
  };
  auto normalizeSigned = [](std::vector<double>& v) {
    double pos = 0.0, neg = 0.0;
    for (double x : v) (x > 0.0 ? pos : neg) += x;
    for (double& x : v) x = x > 0.0 ? x / pos : x / -neg;
  };
  normalizeSum(k.gaussian);
  normalizeSigned(k.edge);
  normalizeSigned(k.point);
  return k;
}

// |gradient| of the achromatic channel under one derivative kernel, x and y combined.
std::vector<float> featureMagnitude(const std::vector<float>& a, int w, int h,
                                    const std::vector<double>& derivative,
                                    const std::vector<double>& gaussian) {
  const auto dx = convolveSeparable(a, w, h, derivative, gaussian, Border::kClampToEdge);
  const auto dy = convolveSeparable(a, w, h, gaussian, derivative, Border::kClampToEdge);
  std::vector<float> out(a.size());
  forEachPixel(a.size(), [&](std::size_t i) {
    out[i] = static_cast<float>(std::hypot(static_cast<double>(dx[i]), static_cast<double>(dy[i])));
  });
  return out;
}

// Stage 3's magnitudes of one image: edges and points of its achromatic channel.
struct Features {
  std::vector<float> edge, point;
};

Features features(const OpponentImage& image, int w, int h, const FeatureKernels& k) {
  return {featureMagnitude(image.achromatic, w, h, k.edge, k.gaussian),
          featureMagnitude(image.achromatic, w, h, k.point, k.gaussian)};
}

std::vector<float> featureDifference(const Features& ref, const Features& test) {
  std::vector<float> out(ref.edge.size());
  forEachPixel(out.size(), [&](std::size_t i) {
    const double edge = std::abs(static_cast<double>(ref.edge[i]) - test.edge[i]);
    const double point = std::abs(static_cast<double>(ref.point[i]) - test.point[i]);
    // Each magnitude is at most sqrt(2) (two unit components): 1/sqrt(2) maps into [0, 1].
    out[i] = static_cast<float>(std::pow(std::max(edge, point) / std::sqrt(2.0), kQf));
  });
  return out;
}

// What FLIP derives from one image alone. A sweep compares every setting of a scene with the
// same truth, so the reference's half is remembered (ReferenceMemo) rather than made per row.
struct ImageStages {
  std::vector<dvec3> lab;
  Features features;
};

ImageStages imageStages(const ChannelSet& set, const FlipSettings& settings) {
  const OpponentImage o = toOpponent(set, settings.encoding);
  return {filteredLab(o, set.width, set.height, csfFilters(settings.pixelsPerDegree)),
          features(o, set.width, set.height, featureKernels(settings.pixelsPerDegree))};
}

// The last references' stages, found by their exact values (not a hash: two images that
// differ anywhere are two entries), within a byte budget so that large images do not pile up.
class ReferenceMemo {
 public:
  std::shared_ptr<const ImageStages> stages(const ChannelSet& set, const FlipSettings& settings) {
    {
      const std::lock_guard lock(mutex_);
      for (const Entry& e : entries_) {
        if (e.key.matches(set, settings)) return e.stages;
      }
    }
    auto made = compute(set, settings);
    Key key{set.width, set.height, settings.pixelsPerDegree, settings.encoding, {}};
    for (const auto& plane : set.planes) key.values.insert(key.values.end(), plane.begin(), plane.end());
    const std::size_t bytes = key.values.size() * sizeof(float) + made->lab.size() * sizeof(dvec3) +
                              2 * made->features.edge.size() * sizeof(float);
    if (bytes > kBudgetBytes / 2) return made;  // too big to keep
    const std::lock_guard lock(mutex_);
    entries_.push_front({std::move(key), made, bytes});
    used_ += bytes;
    while (used_ > kBudgetBytes) {
      used_ -= entries_.back().bytes;
      entries_.pop_back();
    }
    return made;
  }

 private:
  static constexpr std::size_t kBudgetBytes = std::size_t{64} << 20;
  struct Key {
    int width, height;
    double ppd;
    ColorEncoding encoding;
    std::vector<float> values;  // the planes one after the other
    // Bit patterns, not ==: the values are finite here (checked before), and -0 vs +0 must
    // not meet as one. Compared in place: a hit copies nothing.
    [[nodiscard]] bool matches(const ChannelSet& set, const FlipSettings& settings) const {
      if (width != set.width || height != set.height || ppd != settings.pixelsPerDegree ||
          encoding != settings.encoding || values.size() != set.channelCount() * set.pixelCount()) {
        return false;
      }
      const float* stored = values.data();
      for (const auto& plane : set.planes) {
        if (plane.size() != set.pixelCount() || std::memcmp(stored, plane.data(), plane.size_bytes()) != 0) {
          return false;
        }
        stored += plane.size();
      }
      return true;
    }
  };
  struct Entry {
    Key key;
    std::shared_ptr<const ImageStages> stages;
    std::size_t bytes;
  };
  static std::shared_ptr<const ImageStages> compute(const ChannelSet& set, const FlipSettings& settings) {
    return std::make_shared<const ImageStages>(imageStages(set, settings));
  }
  std::mutex mutex_;
  std::deque<Entry> entries_;
  std::size_t used_ = 0;
};

ReferenceMemo& referenceMemo() {
  static ReferenceMemo memo;
  return memo;
}

}  // namespace

double pixelsPerDegree(const ViewingConditions& v) {
  if (!(v.distanceMeters > 0.0 && v.displayWidthPixels > 0.0 && v.displayWidthMeters > 0.0)) {
    throw makeError("FLIP viewing conditions must be positive (distance {} m, width {} px, {} m)",
                    v.distanceMeters, v.displayWidthPixels, v.displayWidthMeters);
  }
  return v.distanceMeters * (v.displayWidthPixels / v.displayWidthMeters) * kPi / 180.0;
}

FlipResult flip(const ChannelSet& reference, const ChannelSet& test, const FlipSettings& settings) {
  const double ppd = settings.pixelsPerDegree;
  if (!(ppd > 0.0 && ppd <= kMaxPixelsPerDegree)) {
    throw makeError("FLIP: pixels per degree {} must be in (0, {}]", ppd, kMaxPixelsPerDegree);
  }
  requireSameShape(reference, test, "reference", "test");
  if (reference.channelCount() != 1 && reference.channelCount() != 3) {
    throw makeError("FLIP compares grey (1 channel) or RGB (3 channels) images, got {} ({})",
                    reference.channelCount(), reference.describe());
  }
  const Mask all("all", reference.width, reference.height, true);
  requireFiniteInside(reference, all, "reference");
  requireFiniteInside(test, all, "test");

  const std::shared_ptr<const ImageStages> r = referenceMemo().stages(reference, settings);
  const ImageStages t = imageStages(test, settings);

  FlipResult out;
  out.width = reference.width;
  out.height = reference.height;
  out.colorDifference = colorDifference(r->lab, t.lab);
  out.featureDifference = featureDifference(r->features, t.features);
  out.map.resize(out.colorDifference.size());
  forEachPixel(out.map.size(), [&](std::size_t i) {
    // Stage 4: features sharpen the colour error (an exponent below 1 raises it).
    out.map[i] = static_cast<float>(
        std::pow(static_cast<double>(out.colorDifference[i]), 1.0 - out.featureDifference[i]));
  });
  double sum = 0.0;  // in pixel order: the same sum on any thread count
  for (float v : out.map) sum += v;
  out.mean = sum / static_cast<double>(out.map.size());
  return out;
}

}  // namespace fxt::metrics
