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

  // Left: the inputs, the buttons, the status and the figures.
  auto* left = new QWidget;
  auto* ll = new QVBoxLayout(left);
  form_ = new QFormLayout;
  out_ = new PathField(PathField::Kind::Folder, "Output folder");
  form_->addRow("output folder", out_);
  ll->addLayout(form_);
  auto* buttons = new QHBoxLayout;
  run_ = new QPushButton(QString("Run %1").arg(command_));
  cancel_ = new QPushButton("Cancel");
  cancel_->setEnabled(false);
  cancel_->setToolTip("SIGTERM to the command (a command that moves the robot stops it)");
  buttons->addWidget(run_);
  buttons->addWidget(cancel_);
  ll->addLayout(buttons);
  status_ = new QLabel("not run yet");
  status_->setWordWrap(true);
  status_->setTextFormat(Qt::PlainText);
  ll->addWidget(status_);
  live_ = new QVBoxLayout;
  ll->addLayout(live_);
  figures_label_ = new QLabel;
  figures_label_->setTextFormat(Qt::RichText);
  figures_label_->setWordWrap(true);
  figures_label_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  ll->addWidget(figures_label_);
  ll->addStretch(1);
  auto* left_scroll = new QScrollArea;
  left_scroll->setWidget(left);
  left_scroll->setWidgetResizable(true);
  split->addWidget(left_scroll);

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
  right->setStretchFactor(0, 1);
  right->setStretchFactor(1, 2);
  split->addWidget(right);
  split->setStretchFactor(0, 2);
  split->setStretchFactor(1, 3);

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
  output_.clear(), partial_.clear(), figures_.clear(), plot_files_.clear();
  for (QLabel* l : plot_labels_) l->deleteLater();
  plot_labels_.clear();
  figures_label_->clear();
  log_->clear();
  log_->appendPlainText("$ " + QFileInfo(program_).fileName() + " " + args.join(' '));
  exit_code_ = -1;
  on_start();
  delete proc_;
  proc_ = new QProcess(this);
  proc_->setProcessChannelMode(QProcess::MergedChannels);  // messages and figures in the order they came
  connect(proc_, &QProcess::readyReadStandardOutput, this, &CommandPage::on_output);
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

void CommandPage::on_output() {
  const QString chunk = QString::fromLocal8Bit(proc_->readAllStandardOutput());
  output_ += chunk;
  partial_ += chunk;
  // Whole lines only: a figure is never parsed from half a line.
  for (int nl; (nl = partial_.indexOf('\n')) >= 0;) {
    const QString line = partial_.left(nl);
    partial_.remove(0, nl + 1);
    log_->appendPlainText(line);
    on_line(line);
  }
}

void CommandPage::on_finished(int code, QProcess::ExitStatus st) {
  on_output();
  if (!partial_.isEmpty()) log_->appendPlainText(partial_), on_line(partial_), partial_.clear();
  run_->setEnabled(true), cancel_->setEnabled(false);
  running_uses_cell_ = false;
  QString last;  // the command's last message: on a failure, why
  const QStringList lines = output_.split('\n', Qt::SkipEmptyParts);
  for (auto it = lines.rbegin(); it != lines.rend(); ++it)
    if (!it->startsWith("wrote ")) {
      last = it->trimmed();
      break;
    }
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
  QString t = "<table>";
  for (const Figure& f : figures_)
    t += QString("<tr><td>%1</td><td style='padding-left:8px'><b>%2</b></td></tr>").arg(f.name.toHtmlEscaped(), f.value.toHtmlEscaped());
  figures_label_->setText(figures_.empty() ? QString() : t + "</table>");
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
