// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/io/labels_io.h"

#include <gtest/gtest.h>

#include "io/io_test_util.h"

namespace polyskel::io {
namespace {

using test::expect_io_error;
using test::ScratchDir;

TEST(LabelsIo, RoundTrip) {
  ScratchDir dir;
  Eigen::VectorXi labels(13);
  labels << 0, 1, 2, 3, 4, 5, 5, 4, 3, 2, 1, 0, 3;
  write_labels(dir / "labels.txt", labels);
  EXPECT_EQ(read_labels(dir / "labels.txt"), labels);
  EXPECT_EQ(read_labels(dir / "labels.txt", 13), labels);
}

TEST(LabelsIo, ReadsAnyWhitespaceLayout) {
  ScratchDir dir;
  const auto path = dir.write("spaced.txt", "0 1\t2\r\n\n3\n  4 5");
  Eigen::VectorXi expected(6);
  expected << 0, 1, 2, 3, 4, 5;
  EXPECT_EQ(read_labels(path, 6), expected);
}

TEST(LabelsIo, ErrorsNameTheLineOfTheFirstBadValue) {
  ScratchDir dir;
  const auto out_of_range = dir.write("six.txt", "0\n1\n6\n7\n");
  expect_io_error([&] { (void)read_labels(out_of_range); }, out_of_range, "'6'", 3);
  const auto negative = dir.write("negative.txt", "0 1\n-1\n");
  expect_io_error([&] { (void)read_labels(negative); }, negative, "'-1'", 2);
  const auto garbage = dir.write("garbage.txt", "0\n1\n2.5\n");
  expect_io_error([&] { (void)read_labels(garbage); }, garbage, "'2.5'", 3);
  const auto too_many = dir.write("many.txt", "0\n1\n2\n3\n");
  expect_io_error([&] { (void)read_labels(too_many, 3); }, too_many, "more labels than the 3", 4);
  const auto too_few = dir.write("few.txt", "0\n1\n");
  expect_io_error([&] { (void)read_labels(too_few, 3); }, too_few, "2 labels, expected 3");
  const auto empty = dir.write("empty.txt", "");
  expect_io_error([&] { (void)read_labels(empty); }, empty, "empty");
  EXPECT_EQ(read_labels(empty, 0).size(), 0);
  expect_io_error([&] { (void)read_labels(dir / "missing.txt"); }, dir / "missing.txt", "not found");
}

TEST(LabelsIo, WriteRefusesValuesOutsideTheSixLabels) {
  ScratchDir dir;
  Eigen::VectorXi labels(2);
  labels << 0, 6;
  EXPECT_THROW(write_labels(dir / "bad.txt", labels), InvalidInputError);
  EXPECT_FALSE(std::filesystem::exists(dir / "bad.txt"));
}

}  // namespace
}  // namespace polyskel::io
