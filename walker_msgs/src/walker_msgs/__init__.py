"""walker_msgs: the walker suite's messages (walker_msgs.msg, walker_msgs.srv, generated) and the
conventions that go with them (walker_msgs.conventions)."""
