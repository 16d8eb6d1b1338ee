#pragma once
// SIGINT / SIGTERM turn into a flag that service loops poll.

namespace flexmdo::dds {

/// Installs SIGINT and SIGTERM handlers that set the shutdown flag.
void install_shutdown_handlers();
/// True once SIGINT or SIGTERM arrived (or request_shutdown was called).
bool shutdown_requested();
void request_shutdown();

}  // namespace flexmdo::dds
