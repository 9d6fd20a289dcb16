// sequence_bench: wall time of Sequence() (Pieńkosz's Algorithm 1) and of the
// drop filter on large synthetic pallets, for docs/BENCHMARKS.md.
//
//   sequence_bench [--boxes N] [--repeat R] [--seed S]
//
// Instances (all N boxes, default 1728 = the largest set-s2 order):
//   grid       N cubes of 100 mm stacked in a 12 x 12 x 12 block (all packable)
//   supported  a 1200 x 800 pallet filled like the cover representation with
//              full vertical support: random layers on the deck, random layers
//              on each box's top face (Theorem 4: always one-sided)
//   dropped    random boxes (100-400 mm) dropped at random spots onto the
//              growing height field (often not packable: time to the proof)
// Each input is shuffled into a gravity order (boxes under a box first) so
// Algorithm 1 has to reorder it. Prints one line per instance and model:
// median / max wall ms over R runs and the outcome.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "planner/sequence/loading_sequence.h"

namespace palletplan::sequence {
namespace {

std::vector<Box> Grid(int n) {
  std::vector<Box> boxes;
  for (int z = 0; static_cast<int>(boxes.size()) < n; ++z)
    for (int x = 0; x < 12 && static_cast<int>(boxes.size()) < n; ++x)
      for (int y = 0; y < 12 && static_cast<int>(boxes.size()) < n; ++y)
        boxes.push_back({x * 100, y * 100, z * 100, 100, 100, 100});
  return boxes;
}

void Layer(std::mt19937& rng, int64_t x0, int64_t y0, int64_t lx, int64_t ly, int64_t z, int attempts,
           std::vector<Box>& out) {
  std::vector<Box> layer;
  for (int t = 0; t < attempts; ++t) {
    const int64_t sx = std::uniform_int_distribution<int64_t>(std::min<int64_t>(lx, 80), std::max<int64_t>(80, lx / 2))(rng);
    const int64_t sy = std::uniform_int_distribution<int64_t>(std::min<int64_t>(ly, 80), std::max<int64_t>(80, ly / 2))(rng);
    if (sx > lx || sy > ly) continue;
    Box b{x0 + std::uniform_int_distribution<int64_t>(0, lx - sx)(rng),
          y0 + std::uniform_int_distribution<int64_t>(0, ly - sy)(rng), z, sx, sy,
          std::uniform_int_distribution<int64_t>(80, 300)(rng)};
    bool free = true;
    for (const Box& o : layer) free = free && !Interpenetrate(o, b);
    if (free) layer.push_back(b);
  }
  out.insert(out.end(), layer.begin(), layer.end());
}

std::vector<Box> Supported(std::mt19937& rng, int n) {
  std::vector<Box> boxes;
  Layer(rng, 0, 0, 1200, 800, 0, 400, boxes);
  for (size_t i = 0; i < boxes.size() && static_cast<int>(boxes.size()) < n; ++i) {
    const Box b = boxes[i];
    Layer(rng, b.x, b.y, b.size_x, b.size_y, b.max_z(), 6, boxes);
  }
  boxes.resize(std::min<size_t>(boxes.size(), n));
  return boxes;
}

std::vector<Box> Dropped(std::mt19937& rng, int n) {
  std::vector<Box> boxes;
  std::uniform_int_distribution<int64_t> size(10, 40);
  while (static_cast<int>(boxes.size()) < n) {
    Box b{0, 0, 0, size(rng) * 10, size(rng) * 10, size(rng) * 10};
    b.x = std::uniform_int_distribution<int64_t>(0, (1200 - b.size_x) / 10)(rng) * 10;
    b.y = std::uniform_int_distribution<int64_t>(0, (800 - b.size_y) / 10)(rng) * 10;
    for (const Box& o : boxes)
      if (FootprintOverlap(o, b) > 0) b.z = std::max(b.z, o.max_z());
    boxes.push_back(b);
  }
  return boxes;
}

// A random gravity order: repeatedly a random box all of whose supporters
// (boxes under it, footprints overlapping) are already in.
std::vector<Box> ShuffleGravity(std::mt19937& rng, const std::vector<Box>& boxes) {
  const size_t n = boxes.size();
  std::vector<std::vector<int>> above(n);
  std::vector<int> below(n, 0);
  for (size_t i = 0; i < n; ++i)
    for (size_t j = 0; j < n; ++j)
      if (i != j && boxes[i].max_z() <= boxes[j].z && FootprintOverlap(boxes[i], boxes[j]) > 0) {
        above[i].push_back(static_cast<int>(j));
        ++below[j];
      }
  std::vector<int> ready;
  for (size_t i = 0; i < n; ++i)
    if (below[i] == 0) ready.push_back(static_cast<int>(i));
  std::vector<Box> out;
  while (!ready.empty()) {
    const size_t k = std::uniform_int_distribution<size_t>(0, ready.size() - 1)(rng);
    const int v = ready[k];
    ready[k] = ready.back();
    ready.pop_back();
    out.push_back(boxes[v]);
    for (int w : above[v])
      if (--below[w] == 0) ready.push_back(w);
  }
  return out;
}

double Ms(std::chrono::steady_clock::duration d) {
  return std::chrono::duration<double, std::milli>(d).count();
}

}  // namespace
}  // namespace palletplan::sequence

int main(int argc, char** argv) {
  using namespace palletplan;
  using namespace palletplan::sequence;
  int n = 1728, repeat = 5;
  unsigned seed = 1;
  const char* usage = "usage: sequence_bench [--boxes N >= 2] [--repeat R >= 1] [--seed S]\n";
  for (int i = 1; i < argc; i += 2) {
    if (!std::strcmp(argv[i], "--help") || !std::strcmp(argv[i], "-h")) {
      std::printf("%s", usage);
      return 0;
    }
    const bool known = !std::strcmp(argv[i], "--boxes") || !std::strcmp(argv[i], "--repeat") ||
                       !std::strcmp(argv[i], "--seed");
    if (!known || i + 1 >= argc) {
      std::fprintf(stderr, "sequence_bench: %s %s\n%s", argv[i],
                   known ? "needs a value" : "is not an option", usage);
      return 2;
    }
    const int v = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--boxes")) n = v;
    else if (!std::strcmp(argv[i], "--repeat")) repeat = v;
    else seed = static_cast<unsigned>(v);
  }
  if (n < 2 || repeat < 1) {
    std::fprintf(stderr, "sequence_bench: --boxes must be >= 2 and --repeat >= 1\n%s", usage);
    return 2;
  }
  std::mt19937 rng(seed);
  struct Instance {
    const char* name;
    std::vector<Box> boxes;
  };
  std::vector<Instance> instances = {{"grid", Grid(n)}, {"supported", Supported(rng, n)},
                                     {"dropped", Dropped(rng, n)}};
  std::printf("instance   boxes model        median_ms  max_ms  outcome\n");
  for (Instance& inst : instances) {
    inst.boxes = ShuffleGravity(rng, inst.boxes);
    for (RobotModel robot : {RobotModel::kOneSided, RobotModel::kMultiSided, RobotModel::kTopFront}) {
      std::vector<double> ms;
      std::string outcome;
      for (int r = 0; r < repeat; ++r) {
        const auto t0 = std::chrono::steady_clock::now();
        const SequenceResult res = Sequence(inst.boxes, robot);
        ms.push_back(Ms(std::chrono::steady_clock::now() - t0));
        if (const auto* np = std::get_if<NotRobotPackable>(&res))
          outcome = "not packable, " + std::to_string(np->blocked.size()) + " boxes blocked";
        else
          outcome = "packable";
      }
      std::sort(ms.begin(), ms.end());
      std::printf("%-10s %5zu %-12s %9.1f %7.1f  %s\n", inst.name, inst.boxes.size(),
                  RobotModelName(robot), ms[ms.size() / 2], ms.back(), outcome.c_str());
    }
  }
  // The drop filter as the beam search calls it: for one state (the first
  // m boxes of the supported pallet, in its gravity order), many candidate
  // drops in a row: random boxes dropped onto that state's height field.
  const std::vector<Box>& boxes = instances[1].boxes;
  for (int limit : {FilterOptions{}.max_exact_boxes, -1}) {
    for (RobotModel robot : {RobotModel::kOneSided, RobotModel::kMultiSided}) {
      const auto filter = RobotPackableFilter(robot, {.max_exact_boxes = limit});
      for (size_t m : {std::min<size_t>(100, boxes.size() - 1), boxes.size() / 2,
                       boxes.size() - 1}) {
        const std::vector<Box> placed(boxes.begin(), boxes.begin() + m);
        std::mt19937 crng(7);
        constexpr int kCandidates = 200;
        int accepted = 0, fast = 0;
        double total = 0;
        for (int k = 0; k < kCandidates; ++k) {
          Box c{0, 0, 0, std::uniform_int_distribution<int64_t>(100, 400)(crng),
                std::uniform_int_distribution<int64_t>(100, 400)(crng), 200};
          c.x = std::uniform_int_distribution<int64_t>(0, 1200 - c.size_x)(crng);
          c.y = std::uniform_int_distribution<int64_t>(0, 800 - c.size_y)(crng);
          for (const Box& o : placed)
            if (FootprintOverlap(o, c) > 0) c.z = std::max(c.z, o.max_z());
          bool last = false;
          for (ApproachSide a : {ApproachSide::kFrontRight, ApproachSide::kBackRight,
                                 ApproachSide::kFrontLeft, ApproachSide::kBackLeft}) {
            last |= IsAccessible(placed, c, a);
            if (robot == RobotModel::kOneSided) break;
          }
          fast += last;
          const auto t0 = std::chrono::steady_clock::now();
          accepted += filter(placed, c);
          total += Ms(std::chrono::steady_clock::now() - t0);
        }
        std::printf("filter %-12s max_exact_boxes %4d, state of %4zu boxes: %d candidates, "
                    "%.3f ms per call (first call includes the state's Algorithm 1), "
                    "%d free as last box, %d accepted\n",
                    RobotModelName(robot), limit, m, kCandidates, total / kCandidates, fast,
                    accepted);
      }
    }
  }
  return 0;
}
