#pragma once
// The robot link readout of the operator's window (issue 14, item 3): the robot's RobotLink state as
// the loop copied it into the latest snapshot (ALTER's frame counters, the robot server's socket), or
// the run's final state once it ended. Green while the link is up, red when it is down.
#include <humanpt/robot_link.hpp>

#include <QLabel>
#include <QString>

#include <optional>

namespace humanpt::gui {

/// The readout's text (rich text, a few lines). `link` nullopt: the robot has no link to report (an
/// in-process simulator). `ended`: the run is over (the state is the one it left).
QString link_text(const std::optional<RobotLinkState>& link, bool ended);

class LinkReadout : public QLabel {
  Q_OBJECT
 public:
  explicit LinkReadout(QWidget* parent = nullptr);
  /// A snapshot's link, during the run.
  void show_live(const std::optional<RobotLinkState>& link);
  /// The summary's link, after the run.
  void show_ended(const std::optional<RobotLinkState>& link);
  /// What is shown (for the tests): nullopt before any state or for a robot without a link.
  const std::optional<RobotLinkState>& shown() const { return link_; }

 private:
  void show(const std::optional<RobotLinkState>& link, bool ended);
  std::optional<RobotLinkState> link_;
};

}  // namespace humanpt::gui
