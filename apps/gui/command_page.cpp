#include "command_page.hpp"

#include <QCheckBox>
#include <QComboBox>
#include <QCoreApplication>
#include <QDir>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QTableWidget>
#include <QLabel>
#include <QLineEdit>
#include <QPixmap>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QScrollArea>
#include <QSpinBox>
#include <QSplitter>
#include <QVBoxLayout>

#include <csignal>

namespace humanpt::gui {

QString num(double v, int decimals) { return QString::number(v, 'f', decimals); }

bool need_file(const QString& path, std::vector<Figure>& f) {
  if (QFileInfo::exists(path)) return true;
  f.push_back({QFileInfo(path).fileName(), "not written"});
  return false;
}

QString humanpt_program() { return QDir(QCoreApplication::applicationDirPath()).filePath("humanpt"); }

BoardBox::BoardBox(QWidget* parent) : QGroupBox("Board", parent) {
  auto* f = new QFormLayout(this);
  kind = new QComboBox;
  kind->addItems({"chessboard", "circles", "squares"});
  cols = new QSpinBox;
  rows = new QSpinBox;
  cols->setRange(2, 100), rows->setRange(2, 100);
  cols->setValue(9), rows->setValue(6);
  square_mm = new QDoubleSpinBox;
  pitch_mm = new QDoubleSpinBox;
  for (QDoubleSpinBox* b : {square_mm, pitch_mm}) b->setRange(0.1, 1000), b->setDecimals(3), b->setSuffix(" mm");
  square_mm->setValue(25);
  pitch_mm->setValue(30);
  f->addRow("kind", kind);
  f->addRow("cols", cols);
  f->addRow("rows", rows);
  f->addRow("square (disc spacing)", square_mm);
  f->addRow("pitch (squares)", pitch_mm);
  kind->setToolTip("chessboard: inner corners; circles: discs; squares: the paper's square grid");
  auto sync = [this] { pitch_mm->setEnabled(kind->currentText() == "squares"); };
  connect(kind, &QComboBox::currentTextChanged, this, sync);
  sync();
}

void BoardBox::append_args(QStringList& args) const {
  args << "--board" << kind->currentText() << "--cols" << QString::number(cols->value()) << "--rows"
       << QString::number(rows->value()) << "--square-mm" << QString::number(square_mm->value(), 'g', 10);
  if (kind->currentText() == "squares") args << "--pitch-mm" << QString::number(pitch_mm->value(), 'g', 10);
}

FileList::FileList(QString dialog_title, QString filter, QWidget* parent) : QWidget(parent) {
  auto* l = new QHBoxLayout(this);
  l->setContentsMargins(0, 0, 0, 0);
  edit = new QPlainTextEdit;
  edit->setPlaceholderText("one file per line (or Add...)");
  edit->setMaximumHeight(90);
  edit->setLineWrapMode(QPlainTextEdit::NoWrap);
  auto* col = new QVBoxLayout;
  auto* add = new QPushButton("Add...");
  auto* clear = new QPushButton("Clear");
  col->addWidget(add);
  col->addWidget(clear);
  col->addStretch(1);
  l->addWidget(edit, 1);
  l->addLayout(col);
  connect(add, &QPushButton::clicked, this, [this, dialog_title, filter] {
    const QStringList picked = QFileDialog::getOpenFileNames(this, dialog_title, QString(), filter);
    if (!picked.isEmpty()) set_files(files() + picked);
  });
  connect(clear, &QPushButton::clicked, edit, &QPlainTextEdit::clear);
}

QStringList FileList::files() const {
  QStringList out;
  for (const QString& line : edit->toPlainText().split('\n'))
    if (!line.trimmed().isEmpty()) out << line.trimmed();
  return out;
}

void FileList::set_files(const QStringList& files) { edit->setPlainText(files.join('\n')); }

PathField::PathField(Kind kind, QString dialog_title, QString filter, QWidget* parent) : QWidget(parent) {
  auto* l = new QHBoxLayout(this);
  l->setContentsMargins(0, 0, 0, 0);
  edit = new QLineEdit;
  auto* pick = new QPushButton("...");
  pick->setToolTip(dialog_title);
  l->addWidget(edit, 1);
  l->addWidget(pick);
  connect(pick, &QPushButton::clicked, this, [this, kind, dialog_title, filter] {
    const QString p = kind == Kind::Folder ? QFileDialog::getExistingDirectory(this, dialog_title, path())
                                           : QFileDialog::getOpenFileName(this, dialog_title, path(), filter);
    if (!p.isEmpty()) set_path(p);
  });
}

QString PathField::path() const { return edit->text().trimmed(); }
void PathField::set_path(const QString& p) { edit->setText(p); }

CommandPage::CommandPage(QString command, std::function<QString()> cell_owner, QWidget* parent)
    : QWidget(parent), command_(std::move(command)), cell_owner_(std::move(cell_owner)), program_(humanpt_program()) {
  auto* split = new QSplitter(Qt::Horizontal);
  auto* top = new QHBoxLayout(this);
  top->addWidget(split);

  // Left, top: the inputs and the buttons (scrolling when the window is short).
  auto* left = new QSplitter(Qt::Vertical);
  auto* inputs = new QWidget;
  auto* il = new QVBoxLayout(inputs);
  form_ = new QFormLayout;
  out_ = new PathField(PathField::Kind::Folder, "Output folder");
  form_->addRow("output folder", out_);
  il->addLayout(form_);
  auto* buttons = new QHBoxLayout;
  run_ = new QPushButton(QString("Run %1").arg(command_));
  cancel_ = new QPushButton("Cancel");
  cancel_->setEnabled(false);
  cancel_->setToolTip("SIGTERM to the command (a command that moves the robot stops it)");
  buttons->addWidget(run_);
  buttons->addWidget(cancel_);
  il->addLayout(buttons);
  il->addStretch(1);
  auto* input_scroll = new QScrollArea;
  input_scroll->setWidget(inputs);
  input_scroll->setWidgetResizable(true);
  left->addWidget(input_scroll);
  // Left, bottom: the status, a page's live figures, the result's figures.
  auto* results = new QWidget;
  auto* rl = new QVBoxLayout(results);
  rl->setContentsMargins(0, 0, 0, 0);
  status_ = new QLabel("not run yet");
  status_->setWordWrap(true);
  status_->setTextFormat(Qt::PlainText);
  rl->addWidget(status_);
  live_ = new QVBoxLayout;
  rl->addLayout(live_);
  figures_table_ = new QTableWidget(0, 2);
  figures_table_->setHorizontalHeaderLabels({"figure", "value"});
  figures_table_->verticalHeader()->setVisible(false);
  figures_table_->horizontalHeader()->setSectionResizeMode(0, QHeaderView::ResizeToContents);
  figures_table_->horizontalHeader()->setSectionResizeMode(1, QHeaderView::Stretch);
  figures_table_->setWordWrap(true);
  figures_table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  figures_table_->setMinimumHeight(80);  // it scrolls: the wrapped status line above gets its height first
  rl->addWidget(figures_table_, 1);
  left->addWidget(results);
  left->setSizes({360, 340});
  split->addWidget(left);

  // Right: the command's output, and the plots it drew.
  auto* right = new QSplitter(Qt::Vertical);
  log_ = new QPlainTextEdit;
  log_->setReadOnly(true);
  log_->setMaximumBlockCount(5000);  // a long live run keeps its last lines
  log_->setStyleSheet("font-family: monospace; font-size: 11px;");
  right->addWidget(log_);
  plots_ = new QWidget;
  plots_layout_ = new QVBoxLayout(plots_);
  auto* plot_scroll = new QScrollArea;
  plot_scroll->setWidget(plots_);
  plot_scroll->setWidgetResizable(true);
  right->addWidget(plot_scroll);
  split->addWidget(right);
  right->setSizes({240, 460});
  split->setSizes({560, 700});

  connect(run_, &QPushButton::clicked, this, &CommandPage::run);
  connect(cancel_, &QPushButton::clicked, this, &CommandPage::cancel);
}

CommandPage::~CommandPage() {
  if (!proc_ || proc_->state() == QProcess::NotRunning) return;
  proc_->disconnect(this);
  proc_->terminate();
  if (!proc_->waitForFinished(5000)) proc_->kill(), proc_->waitForFinished(1000);
}

void CommandPage::hide_output_dir() {
  form_->setRowVisible(out_, false);
  out_->setEnabled(false);
}

void CommandPage::set_output_dir(const QString& dir) { out_->set_path(dir); }
QString CommandPage::output_dir() const { return out_->isEnabled() ? out_->path() : QString(); }
bool CommandPage::running() const { return proc_ && proc_->state() != QProcess::NotRunning; }

QString CommandPage::figure(const QString& name) const {
  for (const Figure& f : figures_)
    if (f.name == name) return f.value;
  return {};
}

void CommandPage::set_status(const QString& text, const QString& colour) {
  status_->setText(text);
  status_->setStyleSheet(QString("font-weight: bold; color: %1;").arg(colour));
}

void CommandPage::run() {
  if (running()) return;
  QStringList args;
  if (const QString why = build_arguments(args); !why.isEmpty()) return set_status("not run: " + why, "#c0392b");
  if (out_->isEnabled()) {
    if (output_dir().isEmpty()) return set_status("not run: choose an output folder", "#c0392b");
    args << "--out" << output_dir();
  }
  const QString uses = uses_cell();
  if (!uses.isEmpty() && cell_owner_) {
    if (const QString owner = cell_owner_(); !owner.isEmpty())
      return set_status("refused: this command " + uses + ", and " + owner + ". Stop it first.", "#c0392b");
  }
  if (!QFileInfo(program_).isExecutable())
    return set_status("not run: " + program_ + " is not an executable (humanpt is expected next to humanpt-gui)", "#c0392b");
  args.prepend(command_);
  last_args_ = args;
  output_.clear(), errors_.clear(), printed_.clear(), partial_.clear(), partial_err_.clear(), figures_.clear(), plot_files_.clear();
  for (QLabel* l : plot_labels_) l->deleteLater();
  plot_labels_.clear();
  figures_table_->setRowCount(0);
  log_->clear();
  log_->appendPlainText("$ " + QFileInfo(program_).fileName() + " " + args.join(' '));
  exit_code_ = -1;
  on_start();
  delete proc_;
  proc_ = new QProcess(this);
  // Two channels, read as they come: stdout is block-buffered in a pipe, so a failing command's stderr
  // message may arrive before the stdout it printed earlier; the status takes its reason from stderr.
  proc_->setProcessChannelMode(QProcess::SeparateChannels);
  connect(proc_, &QProcess::readyReadStandardOutput, this, [this] { on_output(QProcess::StandardOutput); });
  connect(proc_, &QProcess::readyReadStandardError, this, [this] { on_output(QProcess::StandardError); });
  connect(proc_, &QProcess::finished, this, &CommandPage::on_finished);
  connect(proc_, &QProcess::errorOccurred, this, [this](QProcess::ProcessError e) {
    if (e != QProcess::FailedToStart) return;
    set_status("could not start " + program_ + ": " + proc_->errorString(), "#c0392b");
    run_->setEnabled(true), cancel_->setEnabled(false);
    emit finished(-1);
  });
  running_uses_cell_ = !uses.isEmpty();
  run_->setEnabled(false), cancel_->setEnabled(true);
  set_status("running " + command_ + " ...", "#b9770e");
  proc_->start(program_, args);
  emit started();
}

void CommandPage::cancel() {
  if (running()) proc_->terminate();
}

void CommandPage::on_output(QProcess::ProcessChannel channel) {
  proc_->setReadChannel(channel);
  const QString chunk = QString::fromLocal8Bit(proc_->readAll());
  const bool err = channel == QProcess::StandardError;
  output_ += chunk;
  (err ? errors_ : printed_) += chunk;
  QString& partial = err ? partial_err_ : partial_;
  partial += chunk;
  // Whole lines only: a figure is never parsed from half a line.
  for (int nl; (nl = partial.indexOf('\n')) >= 0;) {
    const QString line = partial.left(nl);
    partial.remove(0, nl + 1);
    log_->appendPlainText(line);
    if (!err) on_line(line);
  }
}

namespace {
// The last line of `text` that is not a "wrote FILE" line ("" none).
QString last_message(const QString& text) {
  const QStringList lines = text.split('\n', Qt::SkipEmptyParts);
  for (auto it = lines.rbegin(); it != lines.rend(); ++it)
    if (!it->startsWith("wrote ") && !it->trimmed().isEmpty()) return it->trimmed();
  return {};
}
}  // namespace

void CommandPage::on_finished(int code, QProcess::ExitStatus st) {
  on_output(QProcess::StandardOutput);
  on_output(QProcess::StandardError);
  if (!partial_.isEmpty()) log_->appendPlainText(partial_), on_line(partial_), partial_.clear();
  if (!partial_err_.isEmpty()) log_->appendPlainText(partial_err_), partial_err_.clear();
  run_->setEnabled(true), cancel_->setEnabled(false);
  running_uses_cell_ = false;
  const bool failed = st == QProcess::CrashExit || code != 0;
  // A failure's reason is the command's last message on stderr (else on stdout); a success needs none:
  // its figures are below, read from what it wrote.
  QString last;
  if (failed) last = last_message(errors_);
  if (failed && last.isEmpty()) last = last_message(printed_);
  if (!failed) last = out_->isEnabled() ? "done; the figures below are read from " + output_dir() : "done";
  if (st == QProcess::CrashExit) {
    exit_code_ = -1;
    set_status(QString("%1 ended by a signal (cancelled or crashed)%2").arg(command_, last.isEmpty() ? "" : ": " + last),
               "#c0392b");
  } else {
    exit_code_ = code;
    set_status(QString("exit %1%2").arg(code).arg(last.isEmpty() ? "" : ": " + last), code == 0 ? "#1e8449" : "#c0392b");
  }
  read_results(exit_code_, output_dir(), output_, figures_, plot_files_);
  show_results();
  emit finished(exit_code_);
}

void CommandPage::show_results() {
  figures_table_->setRowCount(static_cast<int>(figures_.size()));
  for (int i = 0; i < static_cast<int>(figures_.size()); ++i) {
    figures_table_->setItem(i, 0, new QTableWidgetItem(figures_[i].name));
    auto* v = new QTableWidgetItem(figures_[i].value);
    QFont bold = v->font();
    bold.setBold(true);
    v->setFont(bold);
    figures_table_->setItem(i, 1, v);
  }
  figures_table_->resizeRowsToContents();
  for (const QString& png : plot_files_) {
    auto* caption = new QLabel(QFileInfo(png).fileName());
    auto* img = new QLabel;
    QPixmap pm(png);
    if (pm.isNull()) {
      img->setText(png + ": cannot be read as an image");
    } else {
      img->setPixmap(pm.width() > 640 ? pm.scaledToWidth(640, Qt::SmoothTransformation) : pm);
      img->setToolTip(png);
    }
    plots_layout_->addWidget(caption);
    plots_layout_->addWidget(img);
    plot_labels_.push_back(caption);
    plot_labels_.push_back(img);
  }
}

}  // namespace humanpt::gui
