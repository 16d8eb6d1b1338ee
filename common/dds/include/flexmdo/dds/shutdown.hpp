#pragma once
// SIGINT / SIGTERM turn into a flag that service loops poll.

namespace flexmdo::dds {

/// Installs SIGINT and SIGTERM handlers that set the shutdown flag. When
/// FLEXMDO_STOP_WITH_PARENT holds the pid of this process's parent (as
/// testing::ChildProcess sets it), the parent's death also sends SIGTERM.
void install_shutdown_handlers();
/// True once SIGINT or SIGTERM arrived (or request_shutdown was called).
bool shutdown_requested();
void request_shutdown();

}  // namespace flexmdo::dds
