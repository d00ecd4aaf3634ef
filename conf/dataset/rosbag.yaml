# demonstrations on one topic of a ROS 1 or ROS 2 bag (or a folder of bags), one group, positions in metres:
#   lfd dataset=rosbag dataset.path=my_demos.bag dataset.topic=/ee_pose resample.delta=0.005
_target_: lfd.pipeline.LoadRosbag
path: null            # required (null: the run stops and asks for it)
topic: null           # null: the bag's one readable topic (PoseStamped, TFMessage, JointState, Odometry, PointStamped)
kind: null            # null: from the topic's type; pose | odometry | point | transform | tf | joints
frame: null           # /tf only: the parent frame, e.g. world
child_frame: null     # /tf only: the recorded frame, e.g. tool0
joints: null          # JointState only: joint names (null: every joint of the first message)
group_by: pause       # pause | bag | [[start, end], ...] in seconds from the topic's first stamp
pause_duration: 1.0   # s: a longer stationary interval splits two demonstrations (a shorter hesitation does not)
pause_distance: 0.001 # in the data's unit: less motion than this counts as stationary
stamps: header        # header | receive
orientation: false    # true keeps pose/TF/odometry orientations as q (pose SS needs resample lam)
