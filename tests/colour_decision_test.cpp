// Undecided pixels decided by the frame's own colours (modules/silhouette/colour_decision.h).

#include <catch2/catch.hpp>

#include <opencv2/imgproc.hpp>

#include "voxcap/silhouette/colour_decision.h"

using namespace voxcap;

namespace {

// A frame of a skin-coloured subject, arms spread, before a light wall of nearly the same hue over
// a dark floor, with sensor noise; `truth` is the subject's mask.
cv::Mat subjectFrame(cv::Mat& truth) {
  const cv::Size size(320, 240);
  cv::Mat frame(size, CV_8UC3, cv::Scalar(205, 215, 235));  // BGR: a pale pink wall
  frame.rowRange(170, 240).setTo(cv::Scalar(45, 40, 40));   // the floor
  truth = cv::Mat::zeros(size, CV_8UC1);
  cv::ellipse(truth, cv::Point(160, 110), cv::Size(32, 60), 0, 0, 360, cv::Scalar(255), -1);
  cv::circle(truth, cv::Point(160, 36), 16, cv::Scalar(255), -1);
  cv::line(truth, cv::Point(130, 80), cv::Point(60, 60), cv::Scalar(255), 12);
  cv::line(truth, cv::Point(190, 80), cv::Point(260, 60), cv::Scalar(255), 12);
  cv::line(truth, cv::Point(148, 160), cv::Point(130, 215), cv::Scalar(255), 14);
  cv::line(truth, cv::Point(172, 160), cv::Point(190, 215), cv::Scalar(255), 14);
  frame.setTo(cv::Scalar(120, 150, 200), truth);  // skin
  cv::Mat noise(size, CV_16SC3);
  cv::randn(noise, cv::Scalar::all(0), cv::Scalar::all(4));
  cv::Mat noisy;
  frame.convertTo(noisy, CV_16SC3);
  noisy += noise;
  noisy.convertTo(frame, CV_8UC3);
  return frame;
}

}  // namespace

TEST_CASE("the frame's colours give an undecided torso to the subject and the wall beside it back",
          "[silhouette]") {
  cv::Mat truth;
  const cv::Mat frame = subjectFrame(truth);
  // The background estimate could not decide a convex region around the torso (as its covers
  // leave it): wall on both sides of the torso and the torso itself.
  cv::Mat undecided = cv::Mat::zeros(frame.size(), CV_8UC1);
  cv::ellipse(undecided, cv::Point(160, 105), cv::Size(62, 75), 0, 0, 360, cv::Scalar(255), -1);
  const cv::Mat certain = truth & ~undecided;  // the arms, legs and head outside it
  const cv::Mat decided = decideByColour(frame, certain, undecided);
  const cv::Mat subject = truth & undecided, wall = undecided & ~truth;
  REQUIRE(cv::countNonZero(subject) > 1000);
  REQUIRE(cv::countNonZero(wall) > 1000);
  const double kept = cv::countNonZero(decided & subject) / double(cv::countNonZero(subject));
  const double spilled = cv::countNonZero(decided & wall) / double(cv::countNonZero(wall));
  INFO("subject kept " << kept << ", wall taken " << spilled);
  CHECK(kept > 0.95);
  CHECK(spilled < 0.05);
  CHECK(cv::countNonZero(decided & ~undecided) == 0);  // only the undecided pixels are decided
}

TEST_CASE("without a certain pixel of the subject, the undecided pixels stay the subject's",
          "[silhouette]") {
  cv::Mat truth;
  const cv::Mat frame = subjectFrame(truth);
  cv::Mat undecided = cv::Mat::zeros(frame.size(), CV_8UC1);
  cv::rectangle(undecided, cv::Rect(100, 20, 120, 200), cv::Scalar(255), -1);
  const cv::Mat none = cv::Mat::zeros(frame.size(), CV_8UC1);
  const cv::Mat decided = decideByColour(frame, none, undecided);
  CHECK(cv::countNonZero(decided ^ undecided) == 0);
  CHECK(cv::countNonZero(decideByColour(frame, truth, none)) == 0);
}
