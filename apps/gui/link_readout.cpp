#include "link_readout.hpp"

#include <cmath>

namespace humanpt::gui {
namespace {

QString ms(double s) { return std::isfinite(s) ? QString("%1 ms").arg(1e3 * s, 0, 'f', 1) : QString("-"); }
QString n(std::uint64_t v) { return QString::number(static_cast<qulonglong>(v)); }

}  // namespace

QString link_text(const std::optional<RobotLinkState>& link, bool ended) {
  if (!link) return "link: none (in-process robot)";
  const RobotLinkState& k = *link;
  QString t = QString("link %1 %2: <b style='color:%3'>%4</b>")
                  .arg(to_string(k.kind))
                  .arg(QString::fromStdString(k.endpoint).toHtmlEscaped())
                  .arg(k.connected ? "#1e8449" : "#c0392b")
                  .arg(k.connected ? "UP" : "DOWN");
  if (ended) t += " (run ended)";
  t += "<br>";
  // Short lines: the panel is narrow (about 45 monospace characters) and the label does not wrap.
  if (k.kind == LinkKind::Serial) {
    t += QString("last report %1 ago<br>sent %2, reports %3<br>").arg(ms(k.last_report_age_s), n(k.sent), n(k.received));
    t += QString("late %1, missed %2<br>bad checksum %3, resyncs %4").arg(n(k.late), n(k.missed), n(k.bad_checksum), n(k.resyncs));
  } else {
    t += QString("round trip %1<br>last reply %2 ago<br>").arg(ms(k.round_trip_s), ms(k.last_report_age_s));
    t += QString("requests %1, replies %2<br>timeouts %3, bad %4, stale %5<br>reconnects %6")
             .arg(n(k.sent), n(k.received), n(k.timeouts), n(k.bad_replies), n(k.stale_replies), n(k.reconnects));
  }
  if (!k.last_error.empty()) t += "<br>last error:<br>" + QString::fromStdString(k.last_error).toHtmlEscaped();
  return t;
}

LinkReadout::LinkReadout(QWidget* parent) : QLabel(parent) {
  setTextFormat(Qt::RichText);
  setWordWrap(false);
  setStyleSheet("font-family: monospace;");
  setText("link: (not started)");
}

void LinkReadout::show_live(const std::optional<RobotLinkState>& link) { show(link, false); }
void LinkReadout::show_ended(const std::optional<RobotLinkState>& link) { show(link, true); }

void LinkReadout::show(const std::optional<RobotLinkState>& link, bool ended) {
  link_ = link;
  setText(link_text(link, ended));
}

}  // namespace humanpt::gui
