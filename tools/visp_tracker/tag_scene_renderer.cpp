#include "tools/visp_tracker/tag_scene_renderer.hpp"

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpColVector.h>
#include <visp3/core/vpImage.h>
#include <visp3/robot/vpImageSimulator.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "tools/visp_tracker/tag_texture.hpp"
#include "tools/visp_tracker/visp_image.hpp"
#include "tools/visp_tracker/visp_pose_conversion.hpp"

namespace isc::visp {
namespace {

/// Texels per tag cell: the bilinear lookup then blurs a cell edge over 1/16 of a cell.
constexpr int kTexelsPerCell = 16;

/// One tag of a body: its texture on its plane, and where it sits on the body.
struct RenderedTag {
  vpImageSimulator plane{vpImageSimulator::GRAY_SCALED};
  Pose fTt{};
  bool onObject = true;
};

/// splitmix64: decorrelates (seed, frame) into a seed for the frame's noise stream.
std::uint64_t mix(std::uint64_t x) noexcept {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

/// Separable Gaussian, borders clamped (a real sensor has no black frame around it).
void gaussianBlur(std::vector<double>& image, int width, int height, double sigma, std::vector<double>& scratch) {
  if (sigma <= 0.0) return;
  const int radius = static_cast<int>(std::ceil(3.0 * sigma));
  std::vector<double> kernel(static_cast<std::size_t>(2 * radius + 1));
  double sum = 0.0;
  for (int i = -radius; i <= radius; ++i) {
    sum += kernel[static_cast<std::size_t>(i + radius)] = std::exp(-0.5 * i * i / (sigma * sigma));
  }
  for (double& k : kernel) k /= sum;
  scratch.assign(image.size(), 0.0);
  auto at = [width](int r, int c) { return static_cast<std::size_t>(r) * static_cast<std::size_t>(width) + static_cast<std::size_t>(c); };
  for (int r = 0; r < height; ++r) {
    for (int c = 0; c < width; ++c) {
      double v = 0.0;
      for (int i = -radius; i <= radius; ++i) {
        v += kernel[static_cast<std::size_t>(i + radius)] * image[at(r, std::clamp(c + i, 0, width - 1))];
      }
      scratch[at(r, c)] = v;
    }
  }
  for (int r = 0; r < height; ++r) {
    for (int c = 0; c < width; ++c) {
      double v = 0.0;
      for (int i = -radius; i <= radius; ++i) {
        v += kernel[static_cast<std::size_t>(i + radius)] * scratch[at(std::clamp(r + i, 0, height - 1), c)];
      }
      image[at(r, c)] = v;
    }
  }
}

}  // namespace

struct TagSceneRenderer::Impl {
  TrackerConfig config;
  vpCameraParameters fineCamera;
  int fineWidth = 0;
  int fineHeight = 0;
  std::vector<RenderedTag> tags;
  vpImage<unsigned char> fine;
  std::vector<double> coarse;
  std::vector<double> scratch;
  std::vector<std::size_t> order;
};

TagSceneRenderer::TagSceneRenderer(const TrackerConfig& config) : impl_(std::make_unique<Impl>()) {
  validate(config);
  Impl& m = *impl_;
  m.config = config;
  const int s = config.render.supersampling;
  const CameraIntrinsics& k = config.camera;
  // Pixel centres sit at integers (ViSP's convention): coarse pixel u covers fine pixels
  // s·u … s·u + s − 1, whose centre is s·u + (s − 1)/2.
  CameraIntrinsics fine = k;
  fine.px = k.px * s;
  fine.py = k.py * s;
  fine.u0 = k.u0 * s + 0.5 * (s - 1);
  fine.v0 = k.v0 * s + 0.5 * (s - 1);
  m.fineCamera = cameraParameters(fine);
  m.fineWidth = k.width * s;
  m.fineHeight = k.height * s;
  m.fine.resize(static_cast<unsigned>(m.fineHeight), static_cast<unsigned>(m.fineWidth));

  for (const TagSet* set : {&config.object, &config.gripper}) {
    for (const TagPlacement& placement : set->tags) {
      const TagTexture texture =
          tag36h11Texture(placement.id, kTexelsPerCell, config.render.black, config.render.white);
      vpImage<unsigned char> image;
      toVisp(texture.image, image);
      // vpImageSimulator puts the centres of the texture's corner texels on the plane's
      // corners: inset by half a texel, so every cell edge lands where the printed one is.
      const double half = 0.5 * placement.size * texture.cells / texture.blackCells;
      const double inset = half * (texture.image.width - 1) / texture.image.width;
      // Texture top-left, top-right, bottom-right, bottom-left; tag frame x right, y up.
      const Vec3 corners[4] = {{-inset, inset, 0.0}, {inset, inset, 0.0}, {inset, -inset, 0.0}, {-inset, -inset, 0.0}};
      vpColVector X[4];
      for (int i = 0; i < 4; ++i) {
        const Vec3 f = placement.fTt * corners[i];
        X[i].resize(3);
        for (unsigned j = 0; j < 3; ++j) X[i][j] = f[static_cast<Eigen::Index>(j)];
      }
      RenderedTag tag;
      tag.plane.setInterpolationType(vpImageSimulator::BILINEAR_INTERPOLATION);
      tag.plane.init(image, X);
      tag.fTt = placement.fTt;
      tag.onObject = set == &config.object;
      m.tags.push_back(tag);
    }
  }
}

TagSceneRenderer::~TagSceneRenderer() = default;

GrayImage TagSceneRenderer::render(const SceneTruth& truth, std::uint64_t frame) {
  GrayImage image;
  render(truth, frame, image);
  return image;
}

void TagSceneRenderer::render(const SceneTruth& truth, std::uint64_t frame, GrayImage& image) {
  Impl& m = *impl_;
  const RenderSettings& r = m.config.render;
  const int s = r.supersampling;
  const int width = m.config.camera.width;
  const int height = m.config.camera.height;
  m.fine = static_cast<unsigned char>(r.background);

  // Painter's order: the farthest tag first, so a nearer one covers it.
  std::vector<double> depth(m.tags.size(), 0.0);
  m.order.clear();
  for (std::size_t i = 0; i < m.tags.size(); ++i) {
    RenderedTag& tag = m.tags[i];
    if (tag.onObject ? !truth.objectPresent : !truth.gripperPresent) continue;
    const Pose& cTf = tag.onObject ? truth.cTo : truth.cTg;
    depth[i] = (cTf * tag.fTt.p).z();
    if (depth[i] <= 0.0) continue;  // behind the camera
    tag.plane.setCameraPosition(toHomogeneousMatrix(cTf));
    m.order.push_back(i);
  }
  std::stable_sort(m.order.begin(), m.order.end(), [&](std::size_t a, std::size_t b) { return depth[a] > depth[b]; });
  for (const std::size_t i : m.order) m.tags[i].plane.getImage(m.fine, m.fineCamera);

  // Each pixel integrates its s × s samples (the sensor's fill factor taken as 1).
  m.coarse.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), 0.0);
  const double weight = 1.0 / (s * s);
  for (int row = 0; row < height; ++row) {
    for (int col = 0; col < width; ++col) {
      double sum = 0.0;
      for (int i = 0; i < s; ++i) {
        const unsigned char* line = m.fine[static_cast<unsigned>(row * s + i)] + col * s;
        for (int j = 0; j < s; ++j) sum += line[j];
      }
      m.coarse[static_cast<std::size_t>(row) * static_cast<std::size_t>(width) + static_cast<std::size_t>(col)] =
          sum * weight;
    }
  }
  gaussianBlur(m.coarse, width, height, r.blurSigmaPx, m.scratch);

  image.width = width;
  image.height = height;
  image.pixels.resize(m.coarse.size());
  std::mt19937_64 noise(mix(r.seed ^ mix(frame)));
  std::normal_distribution<double> gauss(0.0, r.noiseStd > 0.0 ? r.noiseStd : 1.0);
  for (std::size_t i = 0; i < m.coarse.size(); ++i) {
    const double v = m.coarse[i] + (r.noiseStd > 0.0 ? gauss(noise) : 0.0);
    image.pixels[i] = static_cast<std::uint8_t>(std::clamp(std::lround(v), 0L, 255L));
  }
}

}  // namespace isc::visp
