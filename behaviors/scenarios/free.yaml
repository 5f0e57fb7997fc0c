# A neutral run for one's own behavior: `hmpc run free --behaviors LIB.so` (or `hmpc run --behaviors LIB.so`)
# starts the robot standing in the library's default cost (--cost for another), with no pushes, no commands and
# nothing measured; --seconds, --weight, --param, --push and the planner's flags apply.
description: standing in the behavior's default cost, no pushes, nothing measured (for one's own behavior)
behavior: stand
start: {pose: standing}
seconds: 10
