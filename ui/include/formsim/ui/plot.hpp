// Figures of runs, in the manner of the paper's Figures 5 and 6: a trajectory
// plot (obstacles, paths, formation snapshots with their free regions,
// contacts) above time series of the formation error, the clearance and the
// leader's command. Drawn with OpenCV core/imgproc only. The data come from a
// PlotRecorder, a StepObserver that reads frames and never touches Box2D.
#pragma once

#include "formsim/scene/scene.hpp"
#include "formsim/sim/frame.hpp"
#include "formsim/sim/metrics.hpp"
#include "formsim/sim/simulation.hpp"
#include "formsim/ui/theme.hpp"

#include <opencv2/core.hpp>

#include <string>
#include <utility>
#include <vector>

namespace formsim::ui {

// One step's numbers for the time series.
struct PlotSample {
  double t = 0;
  double formation_error = 0;  // max over pairs |l - l_d| / d, now
  // Smallest agent-to-obstacle surface distance at this sample (Simulation::clearance_now)
  double min_clearance = 0;
  double leader_speed = 0;      // commanded v of the leader
  double leader_turn_rate = 0;  // commanded w of the leader, rad/s
  int contacts = 0;             // contacts begun so far
};

// The formation at one instant, with the planner's free region then.
struct PlotSnapshot {
  double t = 0;
  std::vector<AgentFrame> agents;
  std::vector<Vec2> free_region;  // world polygon; empty when the planner has none
  // With several formations: the second and later ones' free regions.
  std::vector<std::vector<Vec2>> other_free_regions;
  std::vector<ObstacleShift> obstacle_shifts;  // where the moving obstacles were
  std::vector<Vec2> commanded_slots;           // the reshaped shape commanded then (PlannerView)
};

struct PlotContact {
  double t = 0;
  Vec2 point{0, 0};
};

// Everything a figure shows of one run.
struct RunRecord {
  std::string label;                     // the planner's name
  std::vector<std::vector<Vec2>> paths;  // per agent, world points
  std::vector<PlotSnapshot> snapshots;   // every snapshot_interval s, and the last frame
  std::vector<PlotSample> samples;       // every step
  std::vector<PlotContact> contacts;
  double end_time = 0;
  bool reached_goal = false;
};

class PlotRecorder : public StepObserver {
 public:
  // Records the current frame of `sim` (the start) at once, then every step.
  explicit PlotRecorder(const Simulation& sim, double snapshot_interval = 1.0);
  void after_step(const Simulation& sim, const Frame& frame) override;
  const RunRecord& record() const { return rec_; }

 private:
  void add(const Frame& frame, double clearance);
  double last_clearance_ = 0;
  double last_clearance_t_ = 0;
  RunRecord rec_;
  double interval_;
  double next_snapshot_ = 0;
  PlotSnapshot last_;
};

// A figure's default size, in pixels.
inline const cv::Size kRunPlotSize{1400, 1800};
inline const cv::Size kComparePlotSize{1400, 1500};
inline const cv::Size kChartPlotSize{1200, 960};

// The figure of one run (`metrics` for the title; may be null).
cv::Mat plot_run(const Scene& scene, const RunRecord& run, const Metrics* metrics,
                 const Theme& theme, cv::Size size = kRunPlotSize);

// Several runs of one scene (one per planner): the leaders' paths on one
// trajectory figure, then bars of the main metrics.
cv::Mat plot_compare(const Scene& scene, const std::vector<RunRecord>& runs,
                     const std::vector<Metrics>& metrics, const Theme& theme,
                     cv::Size size = kComparePlotSize);

// A general line chart, used by the sweep figures.
struct Series {
  std::string label;
  std::vector<double> x, y;  // non-finite y values break the line
  cv::Scalar color;
  bool dashed = false;
  bool markers = true;
};
struct Chart {
  std::string title, xlabel, ylabel;
  std::vector<Series> series;
  std::vector<std::pair<double, std::string>> xticks;  // custom ticks; empty: automatic
  std::vector<std::pair<double, std::string>> vlines;  // marked x values with a note
  bool y_from_zero = true;
};
// Draws `chart` into `area` of `img` (axes, ticks, labels, legend).
void draw_chart(cv::Mat& img, cv::Rect area, const Chart& chart, const Theme& theme);
// A figure of charts stacked vertically, with a title on top.
cv::Mat plot_charts(const std::string& title, const std::vector<Chart>& charts, const Theme& theme,
                    cv::Size size = kChartPlotSize);

// Encodes `img` as PNG and writes it atomically. Throws OutputError.
void write_png(const std::string& path, const cv::Mat& img);

}  // namespace formsim::ui
