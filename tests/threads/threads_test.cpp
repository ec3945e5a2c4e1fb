// `threads` means what it says: at 1 the library runs on the calling thread alone (no thread is
// started: this program stands in for pthread_create and counts the calls), at 2 it starts some,
// and the bytes are the same at any count. A sequence's pipeline and OSMesa's own threads too
// (ss::render::limit_renderer_threads), where the build has them.
#include <dlfcn.h>
#include <pthread.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <system_error>
#include <thread>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>

#include "ss/core/core.hpp"
#include "ss/core/lit_sphere.hpp"
#include "ss/core/row_bands.hpp"
#include "ss/synth/compose.hpp"
#include "ss/synth/synth.hpp"
#include "ss_testing/temp_dir.hpp"
#if SS_TEST_SEQUENCE
#include "ss/mesh/mesh.hpp"
#include "ss/render/renderer.hpp"
#include "ss/sequence/frame_sources.hpp"
#include "ss/sequence/sequence.hpp"
#endif

namespace {

std::atomic<int> threads_started{0};
// When 0 or more: how many more threads may start before pthread_create fails with EAGAIN (as it
// does when the process runs out of threads or memory).
std::atomic<int> starts_left{-1};

}  // namespace

// Every std::thread and std::async(launch::async) of the process comes through here.
extern "C" int pthread_create(pthread_t* thread, const pthread_attr_t* attr, void* (*start)(void*), void* arg) {
  using Create = int (*)(pthread_t*, const pthread_attr_t*, void* (*)(void*), void*);
  static const Create next = reinterpret_cast<Create>(dlsym(RTLD_NEXT, "pthread_create"));
  const int left = starts_left.load();
  if (left == 0) return EAGAIN;
  if (left > 0) starts_left.fetch_sub(1);
  threads_started.fetch_add(1);
  return next(thread, attr, start, arg);
}

namespace {

// The threads `f` started.
template <class F>
int threads_of(F&& f) {
  const int before = threads_started.load();
  f();
  return threads_started.load() - before;
}

// A sphere's normal map and its mask, as files: 400 px, large enough for OpenCV's loops to split
// (at 64 k pixels).
struct Files {
  ss::testing::TempDir dir;
  std::string normals = dir.file("n.png"), mask = dir.file("m.png");
  Files() {
    const int S = 400;
    const double c = 199.5, r = 170;
    cv::Mat n(S, S, CV_32FC3, cv::Scalar(0, 0, 0)), m(S, S, CV_8UC1, cv::Scalar(0));
    for (int y = 0; y < S; ++y) {
      for (int x = 0; x < S; ++x) {
        const double X = (x - c) / r, Y = -(y - c) / r, rr = X * X + Y * Y;
        if (rr >= 1) continue;
        n.at<cv::Vec3f>(y, x) = cv::Vec3f(float(X), float(Y), float(std::sqrt(1 - rr)));
        m.at<std::uint8_t>(y, x) = 255;
      }
    }
    const ss::GBuffer gb = ss::gbuffer_from_normals(n, m);
    ss::write_image(normals, ss::encode_normals(gb));
    ss::write_image(mask, m);
  }
};

ss::StyleAtlas pencil() { return ss::load_atlas(std::string(SS_SOURCE_DIR) + "/data/styles/pencil_hatching.json"); }

bool same(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && (a.empty() || cv::norm(a, b, cv::NORM_INF) == 0);
}

TEST(Threads, IndexBandsOnOneThreadRunOnTheCaller) {
  const std::thread::id caller = std::this_thread::get_id();
  std::vector<int> covered(37, 0);
  std::set<std::thread::id> ids;
  std::mutex m;
  for (const int threads : {1, 2, 3, 0}) {
    std::fill(covered.begin(), covered.end(), 0);
    ids.clear();
    ss::for_index_bands(37, threads, [&](int, int y0, int y1) {
      const std::lock_guard<std::mutex> lock(m);
      ids.insert(std::this_thread::get_id());
      for (int y = y0; y < y1; ++y) ++covered[static_cast<std::size_t>(y)];
    });
    EXPECT_EQ(std::count(covered.begin(), covered.end(), 1), 37) << threads;  // every row once
    EXPECT_EQ(ids.count(caller), 1u) << threads;                                // band 0 on the caller
    EXPECT_EQ(static_cast<int>(ids.size()), std::min(ss::thread_count(threads), 37)) << threads;  // a band a row at most
  }
}

// A band that throws (the caller's or another thread's): the exception reaches the caller once
// every band has finished, and the other bands' rows are all done.
TEST(Threads, IndexBandsCarryABandsExceptionToTheCaller) {
  for (const int threads : {1, 2, 3}) {
    for (int thrower = 0; thrower < threads; ++thrower) {
      std::vector<std::atomic<int>> covered(37);
      const auto run = [&] {
        ss::for_index_bands(37, threads, [&](int band, int y0, int y1) {
          if (band == thrower) throw std::runtime_error("band " + std::to_string(band));
          for (int y = y0; y < y1; ++y) ++covered[static_cast<std::size_t>(y)];
        });
      };
      try {
        run();
        ADD_FAILURE() << threads << " threads, band " << thrower << ": nothing thrown";
      } catch (const std::runtime_error& e) {
        EXPECT_EQ(std::string(e.what()), "band " + std::to_string(thrower)) << threads;
      }
      int done = 0;
      for (const std::atomic<int>& c : covered) done += c.load();
      EXPECT_EQ(done, 37 - (37 * (thrower + 1) / threads - 37 * thrower / threads)) << threads << ", band " << thrower;
    }
  }
}

// A thread that cannot be started: on_threads throws that error once the started ones have
// returned, and no f has run (here each waits on all the others: one could not have returned).
TEST(Threads, OnThreadsThrowsWhenAThreadCannotStart) {
  for (const int allowed : {0, 1, 2}) {
    std::atomic<int> ran{0};
    starts_left = allowed;
    try {
      ss::on_threads(4, [&](int) {
        ++ran;
        while (ran.load() < 4) std::this_thread::yield();
      });
      ADD_FAILURE() << allowed << " started: nothing thrown";
    } catch (const std::system_error& e) {
      EXPECT_EQ(e.code(), std::errc::resource_unavailable_try_again) << allowed;
    }
    starts_left = -1;
    EXPECT_EQ(ran.load(), 0) << allowed << " started";
  }
  std::atomic<int> ran{0};
  ss::on_threads(4, [&](int) { ++ran; });
  EXPECT_EQ(ran.load(), 4);
}

// load_gbuffer with a mask, the default synthesis, compose on the paper and the lit sphere: none
// starts a thread at 1, and 2 gives the same bytes.
TEST(Threads, OneThreadStartsNoneAndTwoGiveTheSameBytes) {
  const Files files;
  ss::StyleAtlas atlas;
  ss::synth::Options one;
  one.threads = 1;
  ss::synth::Options two = one;
  two.threads = 2;
  const ss::synth::Background paper;  // the drawing's paper texture

  ss::GBuffer gb1, gb2;
  ss::synth::Result r1, r2;
  cv::Mat out1, out2, lit1, lit2;
  // OpenCV's own loops follow cv::setNumThreads, process-wide (0: on the calling thread), which
  // analogy_render sets from --threads; the library's threads follow the calls' counts alone.
  const int opencv_threads = cv::getNumThreads();
  cv::setNumThreads(0);
  EXPECT_EQ(threads_of([&] {
              atlas = pencil();
              gb1 = ss::load_gbuffer(files.normals, files.mask, one.band, 1);
              r1 = ss::synth::synthesize(atlas, gb1, one);
              out1 = ss::synth::compose(r1, gb1.mask, atlas, paper, 1);
              lit1 = ss::lit_sphere(atlas, gb1, one.inset, atlas.background, 1);
            }),
            0);
  cv::setNumThreads(opencv_threads);
  EXPECT_GT(threads_of([&] {
              gb2 = ss::load_gbuffer(files.normals, files.mask, two.band, 2);
              r2 = ss::synth::synthesize(atlas, gb2, two);
              out2 = ss::synth::compose(r2, gb2.mask, atlas, paper, 2);
              lit2 = ss::lit_sphere(atlas, gb2, two.inset, atlas.background, 2);
            }),
            0);
  EXPECT_GT(threads_of([&] { ss::load_gbuffer(files.normals, files.mask, one.band, 2); }), 0);
  EXPECT_GT(threads_of([&] { ss::synth::compose(r1, gb1.mask, atlas, paper, 2); }), 0);
  EXPECT_TRUE(same(gb1.normals, gb2.normals) && same(gb1.mask, gb2.mask) && same(gb1.nearest, gb2.nearest) &&
              same(gb1.band_distance, gb2.band_distance));
  for (const auto& [a, b] : {std::pair{&r1.rgb, &r2.rgb}, {&r1.initial, &r2.initial}, {&r1.source, &r2.source},
                             {&r1.coverage, &r2.coverage}}) {
    EXPECT_TRUE(same(*a, *b));
  }
  EXPECT_TRUE(same(out1, out2));
  EXPECT_TRUE(same(lit1, lit2));
  // The coherent search's initial image holds the lit sphere on the object.
  cv::Mat lit_on_object(r1.initial.size(), CV_8UC3, cv::Scalar(0, 0, 0)), initial_on_object = lit_on_object.clone();
  lit1.copyTo(lit_on_object, gb1.mask);
  r1.initial.copyTo(initial_on_object, gb1.mask);
  EXPECT_TRUE(same(lit_on_object, initial_on_object));
}

// A mask the normal map does not fit is refused the same way on one thread and on two.
TEST(Threads, LoadGbufferRefusesTheSameOnOneAndTwo) {
  const Files files;
  const ss::testing::TempDir dir;
  const std::string small = dir.file("small.png");
  ss::write_image(small, cv::Mat(10, 10, CV_8UC1, cv::Scalar(255)));
  std::string what[2];
  for (const int threads : {1, 2}) {
    try {
      ss::load_gbuffer(files.normals, small, 10, threads);
    } catch (const ss::InputError& e) {
      what[threads - 1] = e.what();
    }
  }
  EXPECT_FALSE(what[0].empty());
  EXPECT_EQ(what[0], what[1]);
}

#if SS_TEST_SEQUENCE
// A turntable at 1 thread starts none: its pipeline runs its stages in turn, OSMesa draws on the
// calling thread and keeps no shader cache (each test runs in a process of its own, whose first
// context reads the setting); the frames are those of the pipeline at 2.
TEST(Threads, SequenceOnOneThreadStartsNoneAndGivesThePipelinesBytes) {
  ss::render::limit_renderer_threads(0, false);
  const ss::StyleAtlas atlas = pencil();
  const ss::mesh::Mesh mesh = ss::mesh::load(std::string(SS_SOURCE_DIR) + "/data/meshes/bunny.obj");
  ss::render::CameraOptions camera;
  camera.width = camera.height = 96;
  const auto frames = [&](int threads) {
    ss::synth::Options o;
    o.threads = threads;
    ss::render::Renderer renderer;
    ss::sequence::Orbit orbit(mesh, camera, 12.0, 3);
    std::vector<cv::Mat> out;
    ss::sequence::render_sequence(renderer, orbit, atlas, o, {}, [&](const ss::sequence::Frame& f) {
      out.push_back(f.result.rgb.clone());
    });
    return out;
  };
  const int opencv_threads = cv::getNumThreads();
  cv::setNumThreads(0);
  std::vector<cv::Mat> one, two;
  EXPECT_EQ(threads_of([&] { one = frames(1); }), 0);
  cv::setNumThreads(opencv_threads);
  EXPECT_GT(threads_of([&] { two = frames(2); }), 0);
  ASSERT_EQ(one.size(), 3u);
  ASSERT_EQ(two.size(), 3u);
  for (std::size_t i = 0; i < one.size(); ++i) EXPECT_TRUE(same(one[i], two[i])) << i;
}
#endif

}  // namespace
