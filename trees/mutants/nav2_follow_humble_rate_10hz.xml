<!-- Mutant of trees/nav2/follow_point_humble.xml: RateController at 10 Hz instead of 1 Hz: the path is recomputed at every tick while the robot follows it. -->
<!-- Copied verbatim from ros-navigation/navigation2 (Apache-2.0), nav2_bt_navigator/behavior_trees/follow_point.xml at commit 3c3db59d6969d8ecee8e68468693d006397f4a0c. -->

<!--
  This Behavior Tree follows a dynamic pose to a certain distance
-->

<root main_tree_to_execute="MainTree">
  <BehaviorTree ID="MainTree">
    <PipelineSequence name="NavigateWithReplanning">
      <RateController hz="10.0">
        <Sequence>
          <GoalUpdater input_goal="{goal}" output_goal="{updated_goal}">
            <ComputePathToPose goal="{updated_goal}" path="{path}" planner_id="GridBased"/>
          </GoalUpdater>
         <TruncatePath distance="1.0" input_path="{path}" output_path="{truncated_path}"/>
        </Sequence>
      </RateController>
      <KeepRunningUntilFailure>
        <FollowPath path="{truncated_path}" controller_id="FollowPath"/>
      </KeepRunningUntilFailure>
    </PipelineSequence>
  </BehaviorTree>
</root>
