#pragma once
// A request to stop a long computation: set by an interrupt (Ctrl-C in Python, whose bindings
// install a handler for the length of a call), polled by the loops that can run for seconds
// (the bounded feasibility check, the time allocation, the corridor's rounds, a campaign's
// flights, a flight's steps), which then throw Cancelled. One flag for the process: a signal
// handler may only store to a lock-free atomic.

#include "flatflight/core/errors.h"

namespace flatflight {

/// Thrown by throw_if_cancelled() once a cancellation was requested.
class Cancelled : public Error {
 public:
  Cancelled() : Error("interrupted") {}
};

/// Async-signal-safe: a store to a lock-free atomic.
void request_cancel() noexcept;
void clear_cancel() noexcept;
bool cancel_requested() noexcept;
/// Throws Cancelled when a cancellation was requested.
void throw_if_cancelled();

}  // namespace flatflight
