#include "aploop/fleet/place_recognition.hpp"

#include <gtest/gtest.h>

#include <random>

#include "aploop/core/error.hpp"

namespace aploop::fleet {
namespace {

Descriptor random_descriptor(std::mt19937_64& rng) {
  Descriptor d;
  for (auto& b : d) b = static_cast<std::uint8_t>(rng());
  return d;
}

Descriptor flip(Descriptor d, int bits, std::mt19937_64& rng) {
  for (int i = 0; i < bits; ++i) {
    const auto bit = rng() % 256;
    d[bit >> 3] ^= static_cast<std::uint8_t>(1u << (bit & 7));
  }
  return d;
}

Keyframe keyframe_of(const std::vector<Descriptor>& ds) {
  Keyframe kf;
  kf.robot = "r";
  for (const Descriptor& d : ds) {
    KeyframeFeature f;
    f.descriptor = d;
    kf.features.push_back(f);
  }
  return kf;
}

TEST(Hamming, CountsDifferingBits) {
  Descriptor a{}, b{};
  EXPECT_EQ(hamming(a, b), 0);
  b[0] = 0xff;
  b[31] = 0x01;
  EXPECT_EQ(hamming(a, b), 9);
  b.fill(0xff);
  EXPECT_EQ(hamming(a, b), 256);
}

TEST(MatchFeatures, FindsPerturbedCopiesAndDropsAmbiguousOnes) {
  std::mt19937_64 rng(5);
  std::vector<Descriptor> place;
  for (int i = 0; i < 100; ++i) place.push_back(random_descriptor(rng));
  std::vector<Descriptor> seen;
  for (const Descriptor& d : place) seen.push_back(flip(d, 24, rng));
  Keyframe train = keyframe_of(place);
  // Two near-identical train features: the ratio test must drop the query
  // feature that matches both.
  train.features[1].descriptor = flip(place[0], 2, rng);
  const auto matches = match_features(keyframe_of(seen), train, {});
  int correct = 0, wrong = 0;
  for (const FeatureMatch& m : matches) (m.query == m.train ? correct : wrong)++;
  EXPECT_EQ(wrong, 0);
  EXPECT_GE(correct, 95);
  for (const FeatureMatch& m : matches) EXPECT_NE(m.query, 0);
}

TEST(PlaceIndex, RanksTheKeyframeOfTheSamePlaceFirst) {
  std::mt19937_64 rng(11);
  PlaceIndex index;
  std::vector<std::vector<Descriptor>> places;
  for (int k = 0; k < 50; ++k) {
    std::vector<Descriptor> ds;
    for (int i = 0; i < 200; ++i) ds.push_back(random_descriptor(rng));
    index.add(static_cast<std::size_t>(k), keyframe_of(ds));
    places.push_back(std::move(ds));
  }
  for (int k : {3, 17, 42}) {
    std::vector<Descriptor> seen;
    // Half the place's features re-seen with 30 flipped bits, half new.
    for (int i = 0; i < 100; ++i)
      seen.push_back(flip(places[static_cast<std::size_t>(k)][i], 30, rng));
    for (int i = 0; i < 100; ++i) seen.push_back(random_descriptor(rng));
    const auto candidates = index.query(keyframe_of(seen), [](std::size_t) { return true; });
    ASSERT_FALSE(candidates.empty());
    EXPECT_EQ(candidates.front().keyframe, static_cast<std::size_t>(k));
    EXPECT_LE(candidates.size(), 3u);
    // The filter excludes what the caller forbids.
    const auto others = index.query(
        keyframe_of(seen), [k](std::size_t i) { return i != static_cast<std::size_t>(k); });
    for (const PlaceCandidate& c : others) EXPECT_NE(c.keyframe, static_cast<std::size_t>(k));
  }
}

TEST(PlaceIndex, OptionsValidate) {
  PlaceIndexOptions o;
  o.bits_per_key = 40;
  EXPECT_NE(o.validate().find("place.bits_per_key"), std::string::npos);
  EXPECT_THROW(PlaceIndex{o}, Error);
}

}  // namespace
}  // namespace aploop::fleet
