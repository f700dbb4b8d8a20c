# Hardware abstraction: interfaces, board backend, QEMU-link backend, host fakes (issue 4).
