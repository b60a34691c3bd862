// Generates the island heightmap: fBm value noise times a radial falloff, as a 16-bit
// greyscale PNG. Deterministic for a seed on every platform: its own integer hash, no
// <random> distributions (their output is implementation-defined).
//   island_heightmap OUT.png [SIZE=513] [SEED=7]
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace {

uint32_t hash(int x, int y, uint32_t seed) {
    uint32_t h = seed * 0x9e3779b9u ^ uint32_t(x) * 0x85ebca6bu ^ uint32_t(y) * 0xc2b2ae35u;
    h ^= h >> 16, h *= 0x7feb352du, h ^= h >> 15, h *= 0x846ca68bu, h ^= h >> 16;
    return h;
}

double lattice(int x, int y, uint32_t seed) { return hash(x, y, seed) / 4294967295.0; }

double value_noise(double x, double y, uint32_t seed) {
    const int xi = int(std::floor(x)), yi = int(std::floor(y));
    const double fx = x - xi, fy = y - yi;
    auto fade = [](double t) { return t * t * t * (t * (t * 6 - 15) + 10); };
    const double u = fade(fx), v = fade(fy);
    const double a = lattice(xi, yi, seed), b = lattice(xi + 1, yi, seed);
    const double c = lattice(xi, yi + 1, seed), d = lattice(xi + 1, yi + 1, seed);
    return (a + (b - a) * u) * (1 - v) + (c + (d - c) * u) * v;
}

double fbm(double x, double y, uint32_t seed) {
    double sum = 0, amplitude = 0.5, total = 0;
    for (int octave = 0; octave < 6; ++octave) {
        sum += amplitude * value_noise(x, y, seed + uint32_t(octave) * 101u);
        total += amplitude;
        x *= 2.03, y *= 2.03, amplitude *= 0.5;
    }
    return sum / total;
}

} // namespace

int main(int argc, char **argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: %s OUT.png [SIZE=513] [SEED=7]\n", argv[0]);
        return 2;
    }
    const int size = argc > 2 ? std::atoi(argv[2]) : 513;
    const uint32_t seed = argc > 3 ? uint32_t(std::strtoul(argv[3], nullptr, 10)) : 7u;
    if (size < 2 || size > 8193) {
        std::fprintf(stderr, "island_heightmap: SIZE must be in [2, 8193], got %d\n", size);
        return 2;
    }
    std::vector<uint16_t> pixels(size_t(size) * size);
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
            const double u = double(x) / (size - 1) * 2 - 1, v = double(y) / (size - 1) * 2 - 1;
            // Radial falloff: land in the middle, sea floor (0) at the edges; the noise
            // wobbles the coastline so the island is not a disc.
            const double r = std::sqrt(u * u + v * v) + 0.35 * (fbm(u * 1.5 + 9, v * 1.5 + 3, seed + 7) - 0.5);
            const double falloff = std::clamp(1.0 - r / 0.85, 0.0, 1.0);
            const double n = fbm(u * 3 + 10, v * 3 + 10, seed);
            const double h = std::clamp(std::pow(falloff, 1.5) * (0.35 + 0.9 * n), 0.0, 1.0);
            pixels[size_t(y) * size + x] = uint16_t(std::lround(h * 65535.0));
        }
    auto out = OIIO::ImageOutput::create(argv[1]);
    OIIO::ImageSpec spec(size, size, 1, OIIO::TypeDesc::UINT16);
    if (!out || !out->open(argv[1], spec) || !out->write_image(OIIO::TypeDesc::UINT16, pixels.data()) ||
        !out->close()) {
        std::fprintf(stderr, "island_heightmap: cannot write %s: %s\n", argv[1], OIIO::geterror().c_str());
        return 1;
    }
    return 0;
}
