// The streaming filter gives the batch result sample for sample.
#include "aploop/epf/stream.hpp"

#include <gtest/gtest.h>

#include "aploop/core/error.hpp"
#include "aploop/epf/filter.hpp"
#include "test_util.hpp"

namespace aploop::epf {
namespace {

void expect_stream_equals_batch(const Options& o, std::size_t n, int channels) {
  Array in = testing::noisy_step(1, n, channels, 3.0f, 0.05, 17);
  in.shape = {n};
  const Array batch = filter(in, o);
  StreamFilter stream(channels, o);
  std::vector<float> streamed;
  for (std::size_t i = 0; i < n; ++i) {
    const auto out =
        stream.push(std::span<const float>(in.data.data() + i * static_cast<std::size_t>(channels),
                                           static_cast<std::size_t>(channels)));
    // Output i - latency appears exactly when sample i arrives.
    ASSERT_EQ(out.has_value(), i >= stream.latency()) << i;
    if (out) streamed.insert(streamed.end(), out->begin(), out->end());
  }
  for (const auto& s : stream.flush()) streamed.insert(streamed.end(), s.begin(), s.end());
  ASSERT_EQ(streamed.size(), batch.data.size());
  for (std::size_t i = 0; i < streamed.size(); ++i)
    ASSERT_NEAR(streamed[i], batch.data[i], 1e-4) << i;
}

TEST(Stream, ReferenceEqualsBatch) {
  Options o;
  o.mode = Mode::kReference;
  o.tau = 30;
  expect_stream_equals_batch(o, 400, 6);
  StreamFilter s(6, o);
  EXPECT_EQ(s.latency(), 12u);  // N = 11: k - 1 + kernel radius 2
}

TEST(Stream, ImprovedWithKnownNoiseEqualsBatch) {
  Options o;
  o.noise_sigma = 3;
  o.value_range = 255;
  expect_stream_equals_batch(o, 400, 6);
  o.window = {5};
  expect_stream_equals_batch(o, 97, 1);
}

TEST(Stream, RefusesWhatItCannotDo) {
  EXPECT_THROW(StreamFilter(6, Options{}), Error);  // automatic tau without a noise level
  Options o;
  o.tau = 10;
  StreamFilter s(2, o);
  const float bad[2] = {1.0f, std::numeric_limits<float>::quiet_NaN()};
  EXPECT_THROW((void)s.push(bad), Error);
  const float short_sample[1] = {1.0f};
  EXPECT_THROW((void)s.push(short_sample), Error);
  const float ok[2] = {1.0f, 2.0f};
  (void)s.push(ok);
  EXPECT_THROW((void)s.flush(), Error);  // one sample is shorter than the window
}

}  // namespace
}  // namespace aploop::epf
