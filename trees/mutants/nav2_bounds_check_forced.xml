<!-- Mutant of trees/nav2/navigate_to_pose_w_bounds_check.xml: the bounds check wrapped in ForceSuccess: leaving the bounds is reported but the robot keeps driving. -->
<!-- Copied verbatim from ros-navigation/navigation2 (Apache-2.0), nav2_bt_navigator/behavior_trees/navigate_to_pose_w_bounds_check.xml at commit a3a97043ee93d92fe8d70ec56d183933169beb1c. -->


<!--
  This Behavior Tree plans once to the goal and then continuously checks if the robot is within bounds of the path tracking feedback.
  If the robot goes out of bounds, it will fail immediately.
-->
<root BTCPP_format="4" main_tree_to_execute="NavigateToPoseWBoundsCheck">
  <BehaviorTree ID="NavigateToPoseWBoundsCheck">
    <Sequence>
      <ComputePathToPose goal="{goal}" path="{path}" planner_id="{selected_planner}" error_code_id="{compute_path_error_code}" error_msg="{compute_path_error_msg}"/>
      <ReactiveSequence>
        <ForceSuccess><IsWithinPathTrackingBounds max_error_left="0.2" max_error_right="0.2" max_error_heading="3.14" tracking_feedback="{tracking_feedback}"/></ForceSuccess>
        <FollowPath path="{path}" controller_id="{selected_controller}" error_code_id="{follow_path_error_code}" error_msg="{follow_path_error_msg}" tracking_feedback="{tracking_feedback}"/>
      </ReactiveSequence>
    </Sequence>
  </BehaviorTree>
</root>
