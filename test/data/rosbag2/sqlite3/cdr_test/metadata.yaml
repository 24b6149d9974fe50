rosbag2_bagfile_information:
  compression_format: ''
  compression_mode: ''
  custom_data: null
  duration:
    nanoseconds: 151137181
  files:
  - duration:
      nanoseconds: 151137181
    message_count: 7
    path: cdr_test.db3
    starting_time:
      nanoseconds_since_epoch: 1586406456763032325
  message_count: 7
  relative_file_paths:
  - cdr_test.db3
  ros_distro: rosbags
  starting_time:
    nanoseconds_since_epoch: 1586406456763032325
  storage_identifier: sqlite3
  topics_with_message_count:
  - message_count: 4
    topic_metadata:
      name: /array_topic
      offered_qos_profiles: "- avoid_ros_namespace_conventions: false\n  deadline:
        {nsec: 0, sec: 0}\n  depth: 4\n  durability: 1\n  history: 3\n  lifespan:
        {nsec: 0, sec: 0}\n  liveliness: 1\n  liveliness_lease_duration: {nsec: 0,
        sec: 0}\n  reliability: 1"
      serialization_format: cdr
      type: test_msgs/msg/Arrays
      type_description_hash: 
        RIHS01_a5da8ae4bef962cbf0abe9ccae23f286f2b83e26240c1d5922b8c8ef3b42790d
  - message_count: 3
    topic_metadata:
      name: /test_topic
      offered_qos_profiles: "- avoid_ros_namespace_conventions: false\n  deadline:
        {nsec: 0, sec: 0}\n  depth: 3\n  durability: 1\n  history: 3\n  lifespan:
        {nsec: 0, sec: 0}\n  liveliness: 1\n  liveliness_lease_duration: {nsec: 0,
        sec: 0}\n  reliability: 1"
      serialization_format: cdr
      type: test_msgs/msg/BasicTypes
      type_description_hash: 
        RIHS01_51eee69530ad562d07a90650bd604269c7378cb3d07865da51a199d9416a3371
  version: 8
