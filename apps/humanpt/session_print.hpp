#pragma once
// Printing what a session did (shared by run, calibrate-tip and replay): CLI only, no logic.
#include <humanpt/session/session.hpp>

namespace humanpt::cli {

/// The progress line on stderr (rewritten in place on a terminal).
void print_progress(const SessionProgress& p);
/// Ends the progress line.
void end_progress_line();
/// Why the run ended, whether the robot was stopped, what could not be written (stderr for faults).
void print_end(const SessionSummary& s);
/// The files the session wrote.
void print_files(const SessionSummary& s);

}  // namespace humanpt::cli
