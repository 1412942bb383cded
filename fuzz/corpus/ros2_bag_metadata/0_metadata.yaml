0rosbag2_bagfile_information:
  version: 5
  storage_identifier: sqlite3
  relative_file_paths:
    - tiny_ros2_0.db3
  duration:
    nanoseconds: 100000000
  starting_time:
    nanoseconds_since_epoch: 991000000
  message_count: 10
  topics_with_message_count:
    - topic_metadata:
        name: /imu0
        type: sensor_msgs/msg/Imu
        serialization_format: cdr
        offered_qos_profiles: ''
      message_count: 6
    - topic_metadata:
        name: /cam0/image_raw
        type: sensor_msgs/msg/Image
        serialization_format: cdr
        offered_qos_profiles: ''
      message_count: 2
    - topic_metadata:
        name: /cam1/image_raw
        type: sensor_msgs/msg/Image
        serialization_format: cdr
        offered_qos_profiles: ''
      message_count: 2
  compression_format: ''
  compression_mode: ''
