#pragma once
// One `humanpt` command as a page of the operator's window (issue 14, item 5: the calibration pages use
// the commands rather than copies of them). The page builds the command line from its widgets, runs the
// real `humanpt` program next to humanpt-gui as a QProcess (the GUI thread never waits for it), streams
// its output into the page line by line, and when it ends shows the exit status, the key figures of the
// files it wrote and the PNG plots it drew. A command that moves the robot is refused while the window's
// own session holds the robot.
#include <QGroupBox>
#include <QProcess>
#include <QString>
#include <QStringList>
#include <QWidget>

#include <functional>
#include <vector>

class QComboBox;
class QDoubleSpinBox;
class QFormLayout;
class QLabel;
class QLineEdit;
class QPlainTextEdit;
class QPushButton;
class QSpinBox;
class QTableWidget;
class QVBoxLayout;

namespace humanpt::gui {

/// The `humanpt` program beside this executable (humanpt-gui, and the tests, live in the build's bin/).
QString humanpt_program();

/// A board as calibrate-camera, calibrate-psvs and calibrate-handeye take it: --board, --cols, --rows,
/// --square-mm and (squares only) --pitch-mm.
class BoardBox : public QGroupBox {
  Q_OBJECT
 public:
  explicit BoardBox(QWidget* parent = nullptr);
  void append_args(QStringList& args) const;
  QComboBox* kind = nullptr;  ///< chessboard, circles, squares
  QSpinBox *cols = nullptr, *rows = nullptr;
  QDoubleSpinBox *square_mm = nullptr, *pitch_mm = nullptr;
};

/// A list of files, one per line: typed, pasted, or added with a file dialog.
class FileList : public QWidget {
  Q_OBJECT
 public:
  FileList(QString dialog_title, QString filter, QWidget* parent = nullptr);
  QStringList files() const;  ///< the non-empty lines, trimmed
  void set_files(const QStringList& files);
  QPlainTextEdit* edit = nullptr;
};

/// One path (a file or a folder): typed, or chosen with a dialog.
class PathField : public QWidget {
  Q_OBJECT
 public:
  enum class Kind { OpenFile, Folder };
  PathField(Kind kind, QString dialog_title, QString filter = {}, QWidget* parent = nullptr);
  QString path() const;  ///< trimmed
  void set_path(const QString& p);
  QLineEdit* edit = nullptr;
};

/// A figure of a command's result, as the page shows it.
struct Figure {
  QString name, value;
};

/// A figure's number as the pages print it: fixed, `decimals` after the point.
QString num(double v, int decimals);
/// A file the command should have written: true when it is there, else a figure saying "not written".
bool need_file(const QString& path, std::vector<Figure>& f);

class CommandPage : public QWidget {
  Q_OBJECT
 public:
  /// `command`: the humanpt command (e.g. "calibrate-camera"). `cell_owner`: "" when the window's
  /// session does not hold the cell (robot, camera), else what holds it (asked before a run that uses it).
  CommandPage(QString command, std::function<QString()> cell_owner, QWidget* parent = nullptr);
  /// A command still running is ended with SIGTERM (the CLI stops its robot on it), then killed after 5 s.
  ~CommandPage() override;

  void set_program(const QString& program) { program_ = program; }
  void set_output_dir(const QString& dir);
  QString output_dir() const;
  bool running() const;
  /// The running command uses the cell (robot, camera): the window must not start its session meanwhile.
  bool holds_cell() const { return running() && running_uses_cell_; }
  /// The arguments of the last run (after the program), for the tests and the log.
  const QStringList& last_arguments() const { return last_args_; }
  /// The last run's exit code; -1 before one, or when it crashed or could not start.
  int last_exit_code() const { return exit_code_; }
  const std::vector<Figure>& figures() const { return figures_; }
  /// The value of the figure `name` ("" none).
  QString figure(const QString& name) const;
  /// The plots shown (their file paths) and their labels.
  const QStringList& plot_files() const { return plot_files_; }
  const std::vector<QLabel*>& plot_labels() const { return plot_labels_; }
  QPushButton* run_button() const { return run_; }
  QPushButton* cancel_button() const { return cancel_; }
  QLabel* status_label() const { return status_; }
  QPlainTextEdit* log() const { return log_; }
  /// The command's whole output so far (stdout and stderr, each in order, interleaved as they arrived).
  const QString& output() const { return output_; }

 public slots:
  /// Builds the command line; refuses (status line says why) bad input or a robot held by the session.
  void run();
  /// SIGTERM to the running command.
  void cancel();

 signals:
  void started();
  void finished(int exit_code);

 protected:
  /// The arguments after the command name. @return "" when built, else why not (shown, nothing run).
  virtual QString build_arguments(QStringList& args) const = 0;
  /// What of the cell this run uses ("moves the robot", "reads the cell's camera"), "" nothing: such a
  /// run is refused while the window's session holds the cell.
  virtual QString uses_cell() const { return {}; }
  /// After the exit: the figures of what the command wrote in `out_dir` (and printed in `output`), the
  /// PNGs to show. A file that cannot be read is a figure saying so.
  virtual void read_results(int exit_code, const QString& out_dir, const QString& output, std::vector<Figure>& figures,
                            QStringList& pngs) = 0;
  /// Each complete output line as it comes (live figures).
  virtual void on_line(const QString& line) { (void)line; }
  /// A new run starts (clear the live figures).
  virtual void on_start() {}
  /// Where a page puts its input widgets (the output folder row is already there).
  QFormLayout* form() const { return form_; }
  /// Below the form: room for a page's live figures.
  QVBoxLayout* live_area() const { return live_; }
  void set_status(const QString& text, const QString& colour);
  /// For a command that writes no files (check-mirrors): no output folder row, no --out.
  void hide_output_dir();

 private:
  void on_output(QProcess::ProcessChannel channel);
  void on_finished(int code, QProcess::ExitStatus st);
  void show_results();

  QString command_;
  std::function<QString()> cell_owner_;
  QString program_;
  QProcess* proc_ = nullptr;
  QFormLayout* form_ = nullptr;
  QVBoxLayout* live_ = nullptr;
  PathField* out_ = nullptr;
  QPushButton *run_ = nullptr, *cancel_ = nullptr;
  QLabel* status_ = nullptr;
  QTableWidget* figures_table_ = nullptr;
  QPlainTextEdit* log_ = nullptr;
  QWidget* plots_ = nullptr;
  QVBoxLayout* plots_layout_ = nullptr;
  QStringList last_args_;
  QString output_, errors_, printed_, partial_, partial_err_;  // all, stderr, stdout, unfinished lines
  int exit_code_ = -1;
  bool running_uses_cell_ = false;
  std::vector<Figure> figures_;
  QStringList plot_files_;
  std::vector<QLabel*> plot_labels_;
};

}  // namespace humanpt::gui
